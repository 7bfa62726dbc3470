// Dataflow: creating the nodes' state, classifying finished runs; RunStatus and the
// did-not-run reason counter.

#include "engine/dataflow.hpp"

#include <algorithm>

namespace mcdt::engine_detail {

// ---------------------------------------------------------------------------------------
// RunStatus

void RunStatus::halt(Status st) {
  {
    std::lock_guard<std::mutex> lk(m_);
    if (stop_status_.ok()) stop_status_ = std::move(st);
  }
  halted_.store(true);
  request_stop();
}

void RunStatus::record_error(NodeError e) {
  std::lock_guard<std::mutex> lk(m_);
  if (errors_.size() < kMaxErrorsKept) errors_.push_back(std::move(e));
}

void RunStatus::request_stop() {
  stop_requested_.store(true);
  std::lock_guard<std::mutex> lk(wake_m);
  wake.notify_all();
}

Status RunStatus::status() const {
  std::lock_guard<std::mutex> lk(m_);
  return stop_status_;
}

std::vector<NodeError> RunStatus::errors() const {
  std::lock_guard<std::mutex> lk(m_);
  return errors_;
}

// ---------------------------------------------------------------------------------------
// ReasonCounter

void ReasonCounter::add(const std::string& reason) {
  for (auto& c : counts_)
    if (c.reason == reason) {
      ++c.count;
      return;
    }
  if (counts_.size() < kKept)
    counts_.push_back(ReasonCount{reason, 1});
  else
    ++other_;
}

std::vector<ReasonCount> ReasonCounter::top(std::size_t top) const {
  std::vector<ReasonCount> all = counts_;
  if (other_ > 0) all.push_back(ReasonCount{std::string(kOther), other_});
  std::stable_sort(all.begin(), all.end(), [](const ReasonCount& a, const ReasonCount& b) { return a.count > b.count; });
  if (all.size() > top) all.resize(top);
  return all;
}

// ---------------------------------------------------------------------------------------
// Dataflow

Status Dataflow::create_nodes(PluginRegistry& registry, bool realtime) {
  for (const NodeDef& d : graph_.nodes()) {
    auto inst = registry.create(d.type);
    if (!inst) return inst.status().with_context("node '" + d.name + "' (" + d.type + ")");
    auto n = std::make_unique<NodeState>(d);
    n->instance = std::move(*inst);
    n->context.node_name = d.name;
    n->context.type_name = d.type;
    n->context.robot_id = d.robot_id;
    n->context.seed = d.seed;
    n->context.deterministic = !realtime;
    n->rng.seed(d.seed);
    n->inputs.resize(d.inputs.size());
    for (std::size_t i = 0; i < d.inputs.size(); ++i) n->inputs[i].ring.reset(d.inputs[i].capacity);
    n->output_subscribers.resize(d.outputs.size());
    n->ctx = std::make_unique<Context>(d, n->rng, realtime);
    nodes_.push_back(std::move(n));
  }
  return OkStatus();
}

bool Dataflow::finish_process(NodeState& n, const Status& st) {
  Context& c = *n.ctx;
  Status s = st;
  if (s.ok() && !c.misuse().empty()) s = InvalidArgument(c.misuse());
  if (!s.ok()) {
    ++n.errors;
    c.out.clear();
    NodeError e{n.def.name, n.def.type, c.stamp(), s};
    const bool stop_run = n.def.on_error == ErrorPolicy::kStop;
    Status stop_st = stop_run ? Status(s.code(), e.str()) : Status();
    status_.record_error(std::move(e));
    if (stop_run) status_.halt(std::move(stop_st));
    return false;
  }
  if (c.said_did_not_run()) {
    ++n.dnr;
    n.reasons.add(c.did_not_run_reason());
  } else {
    ++n.runs;
  }
  n.emitted += c.out.size();
  return true;
}

void Dataflow::release_packets() {
  for (auto& n : nodes_) {
    if (n->ctx) {
      n->ctx->release_inputs();
      n->ctx->out.clear();
    }
    for (auto& p : n->inputs) {
      p.ring.clear();
      p.subscribers.clear();
    }
    for (auto& s : n->output_subscribers) s.clear();
  }
  for (auto& n : nodes_) n->ctx.reset();
}

}  // namespace mcdt::engine_detail
