// Port policies and the ProcessContext, shared by the deterministic and the realtime
// scheduler. In realtime mode every function here that touches a node's ports is called
// with that node's mutex held.

#include <limits>

#include "engine/dataflow.hpp"
#include "engine/support.hpp"

namespace mcdt::engine_detail {

// ---------------------------------------------------------------------------------------
// Context

namespace {
template <class Defs>
std::string port_names(const Defs& defs) {
  std::string names;
  for (const auto& d : defs) names += (names.empty() ? "" : ", ") + d.name;
  return names.empty() ? "none" : names;
}
}  // namespace

Context::Context(const NodeDef& def, std::mt19937_64& rng, bool realtime)
    : def_(def), rng_(rng), realtime_(realtime) {
  in.resize(def.inputs.size());
  out.reserve(16);
}

TimeNs Context::now() const { return realtime_ ? steady_now() : now_; }

void Context::begin(TimeNs now, bool tick) {
  now_ = now;
  tick_ = tick;
  dnr_ = eos_ = has_override_ = false;
  service_override_ = 0;
  misuse_.clear();
}

Status Context::did_not_run(const std::string& reason) {
  dnr_ = true;
  dnr_reason_.assign(reason);  // reuses the buffer: no allocation for a reason that fits
  return OkStatus();
}

const Packet& Context::input_ref(std::string_view port) const {
  static const Packet kEmpty;
  const auto& ins = def_.inputs;
  for (std::size_t i = 0; i < ins.size(); ++i)
    if (ins[i].name == port) return in[i];
  report("read undeclared input port '" + std::string(port) + "'; inputs of '" + def_.type +
         "': " + port_names(ins));
  return kEmpty;
}

void Context::emit_packet(std::string_view port, Packet packet) { add_output(port, std::move(packet), 0); }

void Context::emit_packet_after(std::string_view port, Packet packet, TimeNs delay) {
  add_output(port, std::move(packet), delay < 0 ? 0 : delay);
}

void Context::add_output(std::string_view port, Packet packet, TimeNs delay) {
  const auto& outs = def_.outputs;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    if (outs[i].name != port) continue;
    if (packet.empty()) {
      report("emitted an empty packet on output '" + std::string(port) + "'");
      return;
    }
    if (!outs[i].type.matches(packet.type())) {
      report("emitted a " + packet.type().id() + " packet on output '" + std::string(port) + "', which carries " +
             outs[i].type.id);
      return;
    }
    out.push_back(OutItem{static_cast<std::uint32_t>(i), delay, std::move(packet)});
    return;
  }
  if (!misuse_.empty()) return;
  report("emitted on unknown output port '" + std::string(port) + "'; outputs of '" + def_.type +
         "': " + port_names(outs));
}

// ---------------------------------------------------------------------------------------
// Policies

namespace {
void sync_prune(const NodeDef& d, NodeState& n) {
  for (;;) {
    TimeNs tmax = std::numeric_limits<TimeNs>::min();
    for (auto sp : d.sync_ports) {
      const InputState& p = n.inputs[sp];
      if (p.ring.empty()) return;
      tmax = std::max(tmax, p.ring.front().stamp().capture_time);
    }
    bool popped = false;
    for (auto sp : d.sync_ports) {
      InputState& p = n.inputs[sp];
      while (!p.ring.empty() && p.ring.front().stamp().capture_time < tmax - d.sync_tolerance) {
        (void)p.ring.pop();
        ++p.dropped;
        popped = true;
      }
    }
    if (!popped) return;
  }
}

bool sync_ready(const NodeDef& d, const NodeState& n, std::uint64_t& newest_seq) {
  newest_seq = 0;
  for (auto sp : d.sync_ports) {
    const InputState& p = n.inputs[sp];
    if (p.ring.empty()) return false;
    newest_seq = std::max(newest_seq, p.ring.front_seq());
  }
  return true;
}

/// Feedback: the slot's packet unless older than the port's staleness bound (counted
/// once per packet, as stale and not again as dropped).
void read_feedback(const InputDef& d, InputState& p, Packet& slot, TimeNs now) {
  if (p.ring.empty()) return;
  const Packet& f = p.ring.front();
  if (d.max_staleness && now - f.stamp().capture_time > *d.max_staleness) {
    if (!p.stale_counted) {
      ++p.stale;
      p.stale_counted = true;
      p.unread = false;
    }
    return;
  }
  slot = f;
  p.unread = false;
}
}  // namespace

bool Dataflow::store_arrival(NodeState& n, std::uint32_t port, Packet&& pkt) {
  const InputDef& d = n.def.inputs[port];
  InputState& p = n.inputs[port];
  ++p.received;
  const std::uint64_t seq = ++n.arrivals;
  switch (d.kind) {
    case PortKind::kTrigger:
    case PortKind::kQueue:  // a full block queue never gets here
    case PortKind::kSync:
      if (p.ring.full()) {
        (void)p.ring.pop();
        ++p.dropped;
      }
      p.ring.push(std::move(pkt), seq);
      if (d.kind == PortKind::kSync) sync_prune(n.def, n);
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
  }
  return d.triggers;
}

WorkItem Dataflow::pick_work(const NodeState& n, bool ticks) const {
  WorkItem best;
  if (n.pending_tick && ticks) {
    best.kind = WorkItem::kTick;
    return best;
  }
  std::uint64_t best_seq = std::numeric_limits<std::uint64_t>::max();
  for (std::uint32_t i = 0; i < n.inputs.size(); ++i) {
    const PortKind kind = n.def.inputs[i].kind;
    const InputState& p = n.inputs[i];
    if ((kind == PortKind::kTrigger || kind == PortKind::kQueue) && !p.ring.empty() && p.ring.front_seq() < best_seq) {
      best_seq = p.ring.front_seq();
      best.kind = WorkItem::kPort;
      best.port = i;
    }
  }
  std::uint64_t sync_seq = 0;
  if (!n.def.sync_ports.empty() && sync_ready(n.def, n, sync_seq) && sync_seq < best_seq) {
    best.kind = WorkItem::kSync;
    best.port = n.def.sync_ports.front();
  }
  return best;
}

void Dataflow::prepare_inputs(NodeState& n, const WorkItem& item, TimeNs now) {
  Context& c = *n.ctx;
  c.begin(now, item.kind == WorkItem::kTick);
  for (std::uint32_t i = 0; i < n.inputs.size(); ++i) {
    const InputDef& d = n.def.inputs[i];
    InputState& p = n.inputs[i];
    switch (d.kind) {
      case PortKind::kTrigger:
      case PortKind::kQueue:
        if (item.kind == WorkItem::kPort && item.port == i) c.in[i] = p.ring.pop();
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
        read_feedback(d, p, c.in[i], now);
        break;
    }
  }
  switch (item.kind) {
    case WorkItem::kTick:
      c.set_stamp(Stamp{now, n.pending_tick_k, n.def.robot_id});
      n.pending_tick = false;
      break;
    case WorkItem::kPort:
    case WorkItem::kSync:
      c.set_stamp(c.in[item.port].stamp());
      break;
    case WorkItem::kNone:
      c.set_stamp(Stamp{now, 0, n.def.robot_id});
      break;
  }
}

}  // namespace mcdt::engine_detail
