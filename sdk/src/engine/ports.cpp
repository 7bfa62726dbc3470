// Port policies and the ProcessContext, shared by the deterministic and the realtime
// scheduler. In realtime mode every function here that touches a node's ports is called
// with that node's mutex held.

#include <cmath>
#include <limits>

#include "engine/engine_impl.hpp"

namespace mcdt::engine_detail {

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t node_seed(std::uint64_t run_seed, const std::string& node_name) {
  unsigned char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(run_seed >> (8 * i));
  std::uint64_t h = fnv1a64(bytes, sizeof bytes);
  return fnv1a64(node_name.data(), node_name.size(), h);
}

TimeNs tick_time(TimeNs offset, double hz, std::uint64_t k) {
  long double t = static_cast<long double>(k) * 1e9L / static_cast<long double>(hz);
  return offset + static_cast<TimeNs>(std::llround(t));
}

TypeId TypeId::parse(const std::string& id) {
  TypeId t;
  t.id = id;
  auto slash = id.rfind('/');
  if (slash == std::string::npos) {
    t.name = id;
    return t;
  }
  t.name = id.substr(0, slash);
  try {
    t.version = std::stoi(id.substr(slash + 1));
  } catch (...) {
    t.version = 0;
  }
  return t;
}

// ---------------------------------------------------------------------------------------
// Context

Context::Context(Runtime* rt, NodeRt* node) : rt_(rt), node_(node) {
  in.resize(node->inputs.size());
  out.reserve(16);
}

TimeNs Context::now() const { return rt_->realtime() ? steady_now() : now_; }

std::mt19937_64& Context::rng() { return node_->rng; }

Status Context::did_not_run(const std::string& /*reason*/) {
  dnr_ = true;
  return OkStatus();
}

const Packet& Context::input_ref(const std::string& port) const {
  static const Packet kEmpty;
  const auto& ins = node_->inputs;
  for (std::size_t i = 0; i < ins.size(); ++i)
    if (ins[i].name == port) return in[i];
  return kEmpty;
}

void Context::emit_packet(const std::string& port, Packet packet) { add_output(port, std::move(packet), 0); }

void Context::emit_packet_after(const std::string& port, Packet packet, TimeNs delay) {
  add_output(port, std::move(packet), delay < 0 ? 0 : delay);
}

void Context::add_output(const std::string& port, Packet packet, TimeNs delay) {
  const auto& outs = node_->outputs;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    if (outs[i].name != port) continue;
    if (packet.empty()) {
      if (emit_error.empty()) emit_error = "emitted an empty packet on output '" + port + "'";
      return;
    }
    if (!outs[i].type.matches(packet.type())) {
      if (emit_error.empty())
        emit_error = "emitted a " + packet.type().id() + " packet on output '" + port + "', which carries " +
                     outs[i].type.id;
      return;
    }
    out.push_back(OutItem{static_cast<std::uint32_t>(i), delay, std::move(packet)});
    return;
  }
  if (!emit_error.empty()) return;
  std::string names;
  for (const auto& o : outs) names += (names.empty() ? "" : ", ") + o.name;
  emit_error = "emitted on unknown output port '" + port + "'; outputs of '" + node_->type +
               "': " + (names.empty() ? "none" : names);
}

// ---------------------------------------------------------------------------------------
// Policies

namespace {
void sync_prune(NodeRt& n) {
  for (;;) {
    TimeNs tmax = std::numeric_limits<TimeNs>::min();
    for (auto sp : n.sync_ports) {
      const InPort& p = n.inputs[sp];
      if (p.ring.empty()) return;
      tmax = std::max(tmax, p.ring.front().stamp().capture_time);
    }
    bool popped = false;
    for (auto sp : n.sync_ports) {
      InPort& p = n.inputs[sp];
      while (!p.ring.empty() && p.ring.front().stamp().capture_time < tmax - n.sync_tolerance) {
        (void)p.ring.pop();
        ++p.dropped;
        popped = true;
      }
    }
    if (!popped) return;
  }
}
}  // namespace

bool Runtime::store_arrival(NodeRt& n, std::uint32_t port, Packet&& pkt) {
  InPort& p = n.inputs[port];
  ++p.received;
  const std::uint64_t seq = ++n.arrivals;
  switch (p.kind) {
    case PortKind::kTrigger:
    case PortKind::kQueue:  // a full block queue never gets here
      if (p.ring.full()) {
        (void)p.ring.pop();
        ++p.dropped;
      }
      p.ring.push(std::move(pkt), seq);
      break;
    case PortKind::kLatest:
    case PortKind::kFeedback:
      if (!p.ring.empty()) {
        if (p.unread) ++p.dropped;
        (void)p.ring.pop();
      }
      p.ring.push(std::move(pkt), seq);
      p.unread = true;
      p.stale_counted = false;
      break;
    case PortKind::kSync:
      if (p.ring.full()) {
        (void)p.ring.pop();
        ++p.dropped;
      }
      p.ring.push(std::move(pkt), seq);
      sync_prune(n);
      break;
  }
  return p.triggers;
}

WorkItem Runtime::pick_work(NodeRt& n) const {
  WorkItem best;
  if (n.pending_tick && !stopping.load(std::memory_order_relaxed)) {
    best.kind = WorkItem::kTick;
    return best;
  }
  std::uint64_t best_seq = std::numeric_limits<std::uint64_t>::max();
  for (std::uint32_t i = 0; i < n.inputs.size(); ++i) {
    const InPort& p = n.inputs[i];
    if ((p.kind == PortKind::kTrigger || p.kind == PortKind::kQueue) && !p.ring.empty() &&
        p.ring.front_seq() < best_seq) {
      best_seq = p.ring.front_seq();
      best.kind = WorkItem::kPort;
      best.port = i;
    }
  }
  if (!n.sync_ports.empty()) {
    std::uint64_t seq = 0;
    bool ready = true;
    for (auto sp : n.sync_ports) {
      const InPort& p = n.inputs[sp];
      if (p.ring.empty()) {
        ready = false;
        break;
      }
      seq = std::max(seq, p.ring.front_seq());
    }
    if (ready && seq < best_seq) {
      best.kind = WorkItem::kSync;
      best.port = n.sync_ports.front();
    }
  }
  return best;
}

void Runtime::prepare_inputs(NodeRt& n, const WorkItem& item, TimeNs now) {
  Context& c = *n.ctx;
  c.begin(now, item.kind == WorkItem::kTick);
  for (std::uint32_t i = 0; i < n.inputs.size(); ++i) {
    InPort& p = n.inputs[i];
    switch (p.kind) {
      case PortKind::kTrigger:
      case PortKind::kQueue:
        if (item.kind == WorkItem::kPort && item.port == i) {
          c.in[i] = p.ring.pop();
          if (!p.blocked.empty()) {  // deterministic block: the waiting packet moves in
            p.ring.push(std::move(p.blocked.front()), ++n.arrivals);
            p.blocked.pop_front();
          }
        }
        break;
      case PortKind::kSync:
        if (item.kind == WorkItem::kSync) c.in[i] = p.ring.pop();
        break;
      case PortKind::kLatest:
        if (!p.ring.empty()) {
          c.in[i] = p.ring.front();
          p.unread = false;
        }
        break;
      case PortKind::kFeedback:
        if (!p.ring.empty()) {
          const Packet& f = p.ring.front();
          if (p.max_staleness && now - f.stamp().capture_time > *p.max_staleness) {
            if (!p.stale_counted) {
              ++p.stale;
              p.stale_counted = true;
              p.unread = false;  // counted once, as stale, not again as dropped
            }
          } else {
            c.in[i] = f;
            p.unread = false;
          }
        }
        break;
    }
  }
  switch (item.kind) {
    case WorkItem::kTick:
      c.stamp_ = Stamp{now, n.pending_tick_k, n.robot_id};
      n.pending_tick = false;
      break;
    case WorkItem::kPort:
    case WorkItem::kSync:
      c.stamp_ = c.in[item.port].stamp();
      break;
    case WorkItem::kNone:
      c.stamp_ = Stamp{now, 0, n.robot_id};
      break;
  }
}

bool Runtime::finish_process(NodeRt& n, const Status& st) {
  Context& c = *n.ctx;
  Status s = st;
  if (s.ok() && !c.emit_error.empty()) s = InvalidArgument(c.emit_error);
  c.emit_error.clear();
  if (!s.ok()) {
    ++n.errors;
    c.out.clear();
    NodeError e{n.name, n.type, c.stamp_, s};
    const bool stop_run = n.on_error == ErrorPolicy::kStop;
    Status stop_st = stop_run ? Status(s.code(), e.str()) : Status();
    {
      std::lock_guard<std::mutex> lk(status_m);
      if (errors.size() < kMaxErrorsKept) errors.push_back(std::move(e));
    }
    if (stop_run) halt(std::move(stop_st));
    return false;
  }
  if (c.dnr_)
    ++n.dnr;
  else
    ++n.runs;
  n.emitted += c.out.size();
  return true;
}

void Runtime::halt(Status st) {
  {
    std::lock_guard<std::mutex> lk(status_m);
    if (stop_status.ok()) stop_status = std::move(st);
  }
  halted.store(true);
  stop_requested.store(true);
  std::lock_guard<std::mutex> lk(run_m);
  run_cv.notify_all();
}

}  // namespace mcdt::engine_detail
