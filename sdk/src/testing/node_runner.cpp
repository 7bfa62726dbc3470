#include "mcdt/testing/node_runner.hpp"

namespace mcdt::testing {

namespace {
const std::vector<Packet> kNoPackets;
const std::vector<TimeNs> kNoDelays;
const Packet kEmptyPacket;
}  // namespace

NodeRunner::NodeRunner(NodeDescriptor descriptor, std::unique_ptr<Node> node)
    : descriptor_(std::move(descriptor)), node_(std::move(node)) {
  if (!node_) throw std::invalid_argument("NodeRunner: null node");
  if (!descriptor_.inputs().empty()) trigger_ = descriptor_.inputs().front().name;
}

NodeRunner::~NodeRunner() {
  if (node_ && opened_ && !closed_) node_->close();
}

Status NodeRunner::open(const std::map<std::string, ParamValue>& given, NodeContext context) {
  if (opened_) return FailedPrecondition("NodeRunner::open: the node is already open");
  for (const auto& [name, value] : given) {
    (void)value;
    if (!descriptor_.find_param(name)) {
      std::string names;
      for (const auto& p : descriptor_.params()) names += (names.empty() ? "" : ", ") + p.name;
      return InvalidArgument("NodeRunner::open: '" + descriptor_.type_name() +
                             "' declares no parameter '" + name + "' (declared: " + names + ")");
    }
  }
  std::map<std::string, ParamValue> values;
  for (const auto& spec : descriptor_.params()) {
    auto it = given.find(spec.name);
    if (it == given.end()) {
      if (!spec.default_value) {
        return InvalidArgument("NodeRunner::open: parameter '" + spec.name +
                               "' is required (no default) for '" + descriptor_.type_name() + "'");
      }
      values[spec.name] = *spec.default_value;
      continue;
    }
    auto checked = check_param(spec, it->second);
    if (auto* e = std::get_if<ParamError>(&checked)) {
      return InvalidArgument("NodeRunner::open: parameter '" + spec.name + "': " + e->str());
    }
    values[spec.name] = std::get<ParamValue>(checked);
  }
  params_ = Params(std::move(values));
  if (context.type_name.empty()) context.type_name = descriptor_.type_name();
  if (context.node_name.empty()) context.node_name = descriptor_.type_name();
  context_ = context;
  rng_.seed(context.seed);
  Status st = node_->open(params_, context_);
  opened_ = st.ok();
  return st;
}

const PortSpec& NodeRunner::input_spec(const std::string& port) const {
  const PortSpec* p = descriptor_.find_input(port);
  if (!p) {
    std::string names;
    for (const auto& i : descriptor_.inputs()) names += (names.empty() ? "" : ", ") + i.name;
    throw std::invalid_argument("NodeRunner: '" + descriptor_.type_name() + "' has no input port '" +
                                port + "' (inputs: " + names + ")");
  }
  return *p;
}

void NodeRunner::set_input_packet(const std::string& port, Packet packet) {
  const PortSpec& spec = input_spec(port);
  if (!packet.empty() && packet.type().id() != spec.type_id) {
    throw std::invalid_argument("NodeRunner: input '" + port + "' expects " + spec.type_id + ", got " +
                                packet.type().id());
  }
  inputs_[port] = std::move(packet);
}

void NodeRunner::clear_input(const std::string& port) {
  (void)input_spec(port);
  inputs_.erase(port);
}

void NodeRunner::clear_inputs() { inputs_.clear(); }

void NodeRunner::set_trigger(const std::string& port) {
  (void)input_spec(port);
  trigger_ = port;
}

TimeNs NodeRunner::now() const { return now_ ? *now_ : stamp_.capture_time; }

Status NodeRunner::process(bool tick) {
  if (!opened_) throw std::logic_error("NodeRunner::process: open() the node first (or open failed)");
  if (closed_) throw std::logic_error("NodeRunner::process: the node is closed");
  last_run_.clear();
  misuse_.clear();
  last_did_not_run_ = false;
  last_reason_.clear();
  service_time_.reset();
  tick_ = tick;
  if (tick) {
    stamp_ = Stamp{now_ ? *now_ : 0, ++ticks_, context_.robot_id};
  } else {
    auto it = trigger_.empty() ? inputs_.end() : inputs_.find(trigger_);
    stamp_ = (it != inputs_.end() && !it->second.empty()) ? it->second.stamp() : Stamp{};
  }
  ++runs_;
  Status st = node_->process(*this);
  if (!tick && !trigger_.empty()) inputs_.erase(trigger_);
  if (!st.ok()) return st;
  if (!misuse_.empty()) {
    std::string all;
    for (const auto& e : misuse_) all += (all.empty() ? "" : "; ") + e;
    return InvalidArgument("node '" + context_.node_name + "' (" + descriptor_.type_name() + "): " + all);
  }
  return st;
}

void NodeRunner::close() {
  if (opened_ && !closed_) node_->close();
  closed_ = true;
}

const Packet& NodeRunner::input_ref(std::string_view port) const {
  const std::string name(port);
  if (!descriptor_.find_input(name)) {
    std::string names;
    for (const auto& i : descriptor_.inputs()) names += (names.empty() ? "" : ", ") + i.name;
    misuse_.push_back("read undeclared input port '" + name + "' (inputs: " + (names.empty() ? "none" : names) + ")");
    return kEmptyPacket;
  }
  auto it = inputs_.find(port);
  return it == inputs_.end() ? kEmptyPacket : it->second;
}

void NodeRunner::emit_packet(std::string_view port_view, Packet packet) {
  const std::string port(port_view);
  const PortSpec* spec = descriptor_.find_output(port);
  if (!spec) {
    misuse_.push_back("emitted on undeclared output port '" + port + "'");
    return;
  }
  if (packet.type().id() != spec->type_id) {
    misuse_.push_back("output '" + port + "' declared " + spec->type_id + ", emitted " + packet.type().id());
    return;
  }
  outputs_[port].push_back(packet);
  last_run_[port].push_back(std::move(packet));
}

void NodeRunner::emit_packet_after(std::string_view port, Packet packet, TimeNs delay) {
  delays_[std::string(port)].push_back(delay);
  emit_packet(port, std::move(packet));
}

Status NodeRunner::did_not_run(const std::string& reason) {
  ++did_not_run_count_;
  last_did_not_run_ = true;
  last_reason_ = reason;
  reasons_.push_back(reason);
  return OkStatus();
}

const std::vector<Packet>& NodeRunner::outputs(const std::string& port) const {
  auto it = outputs_.find(port);
  return it == outputs_.end() ? kNoPackets : it->second;
}

std::vector<Packet> NodeRunner::take_outputs(const std::string& port) {
  auto it = outputs_.find(port);
  if (it == outputs_.end()) return {};
  std::vector<Packet> out = std::move(it->second);
  outputs_.erase(it);
  return out;
}

void NodeRunner::clear_outputs() { outputs_.clear(); }

std::size_t NodeRunner::emitted_last_run(const std::string& port) const {
  auto it = last_run_.find(port);
  return it == last_run_.end() ? 0 : it->second.size();
}

const std::vector<TimeNs>& NodeRunner::emit_delays(const std::string& port) const {
  auto it = delays_.find(port);
  return it == delays_.end() ? kNoDelays : it->second;
}

}  // namespace mcdt::testing
