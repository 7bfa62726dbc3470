#include "mcdt/descriptor.hpp"

#include "mcdt/pipeline_spec.hpp"

namespace mcdt {

const char* to_string(NodeKind k) {
  switch (k) {
    case NodeKind::kSource: return "source";
    case NodeKind::kSink: return "sink";
    case NodeKind::kDetector: return "detector";
    case NodeKind::kProjection: return "projection";
    case NodeKind::kTracker: return "tracker";
    case NodeKind::kRoiPolicy: return "roi_policy";
    case NodeKind::kBias: return "bias";
    case NodeKind::kController: return "controller";
    case NodeKind::kTransport: return "transport";
    case NodeKind::kFilter: return "filter";
  }
  return "unknown";
}

namespace {
template <class Spec>
const Spec* find_by_name(const std::vector<Spec>& v, const std::string& name) {
  for (const auto& s : v)
    if (s.name == name) return &s;
  return nullptr;
}
}  // namespace

const PortSpec* NodeDescriptor::find_input(const std::string& name) const { return find_by_name(inputs_, name); }
const PortSpec* NodeDescriptor::find_output(const std::string& name) const { return find_by_name(outputs_, name); }
const ParamSpec* NodeDescriptor::find_param(const std::string& name) const { return find_by_name(params_, name); }

const char* to_string(InputPolicy p) {
  switch (p) {
    case InputPolicy::kTrigger: return "trigger";
    case InputPolicy::kLatest: return "latest";
    case InputPolicy::kQueue: return "queue";
    case InputPolicy::kSync: return "sync";
  }
  return "unknown";
}

const char* to_string(SchedulerMode m) {
  return m == SchedulerMode::kRealtime ? "realtime" : "deterministic";
}

const NodeSpec* PipelineSpec::find_node(const std::string& name) const {
  for (const auto& n : nodes)
    if (n.name == name) return &n;
  return nullptr;
}

}  // namespace mcdt
