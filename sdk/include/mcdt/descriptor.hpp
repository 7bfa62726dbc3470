#pragma once
/// \file
/// NodeDescriptor: what a node type is, as static data — kind, ports, parameters, docs.
///
/// The engine validates a whole YAML file against descriptors before constructing any
/// node, and `mcdt inspect` prints them. A node class provides a static `describe()`:
///
/// \code
///   static constexpr mcdt::Input<mcdt::Scalar> kIn{"in"};      // port.hpp: the name and
///   static constexpr mcdt::Output<mcdt::Scalar> kOut{"out"};   // type, written once
///   static mcdt::NodeDescriptor describe() {
///     return mcdt::NodeDescriptor("gain", mcdt::NodeKind::kFilter, "Multiplies a scalar.")
///         .input(kIn, "value to scale")
///         .output(kOut, "scaled value")
///         .param(mcdt::ParamSpec{"gain", mcdt::ParamType::kDouble, 1.0, -1e6, 1e6, {}, {},
///                                "multiplier (unitless)"});
///   }
/// \endcode

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mcdt/message_type.hpp"
#include "mcdt/params.hpp"
#include "mcdt/port.hpp"

namespace mcdt {

class Node;

enum class NodeKind {
  kSource,      ///< produces packets on a clock (camera, simulator world, file reader)
  kSink,        ///< consumes packets (logger, evaluation recorder)
  kDetector,    ///< image + ROI -> boxes
  kProjection,  ///< boxes + pose -> world measurements
  kTracker,     ///< measurements -> fused track
  kRoiPolicy,   ///< track -> next ROI
  kBias,        ///< self-pose bias estimation
  kController,  ///< track + poses -> commands
  kTransport,   ///< moves packets between robots
  kFilter,      ///< any other transformation
};
const char* to_string(NodeKind k);

/// One input or output port.
struct PortSpec {
  std::string name;
  std::string type_id;  ///< MessageType::id(), e.g. "mcdt.Detections/1"
  std::string doc;
  bool optional = false;  ///< inputs only: may stay unconnected
};

class NodeDescriptor {
 public:
  using Factory = std::function<std::unique_ptr<Node>()>;

  NodeDescriptor() = default;
  NodeDescriptor(std::string type_name, NodeKind kind, std::string doc)
      : type_name_(std::move(type_name)), kind_(kind), doc_(std::move(doc)) {}

  /// Declares a typed port (port.hpp); process() uses the same constant.
  template <class T>
  NodeDescriptor& input(const Input<T>& port, std::string doc) {
    return input<T>(std::string(port.name()), std::move(doc));
  }
  /// An input that may stay unconnected (it then reads as empty).
  template <class T>
  NodeDescriptor& optional_input(const Input<T>& port, std::string doc) {
    return optional_input<T>(std::string(port.name()), std::move(doc));
  }
  template <class T>
  NodeDescriptor& output(const Output<T>& port, std::string doc) {
    return output<T>(std::string(port.name()), std::move(doc));
  }

  /// String forms, for plugins without port constants.
  template <class T>
  NodeDescriptor& input(std::string name, std::string doc) {
    inputs_.push_back({std::move(name), message_type<T>().id(), std::move(doc), false});
    return *this;
  }
  template <class T>
  NodeDescriptor& optional_input(std::string name, std::string doc) {
    inputs_.push_back({std::move(name), message_type<T>().id(), std::move(doc), true});
    return *this;
  }
  template <class T>
  NodeDescriptor& output(std::string name, std::string doc) {
    outputs_.push_back({std::move(name), message_type<T>().id(), std::move(doc), false});
    return *this;
  }
  NodeDescriptor& param(ParamSpec spec) {
    params_.push_back(std::move(spec));
    return *this;
  }
  /// Set by the plugin registration macro; users do not call it.
  NodeDescriptor& factory(Factory f) {
    factory_ = std::move(f);
    return *this;
  }

  const std::string& type_name() const { return type_name_; }
  NodeKind kind() const { return kind_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  const Factory& factory() const { return factory_; }

  const PortSpec* find_input(const std::string& name) const;
  const PortSpec* find_output(const std::string& name) const;
  const ParamSpec* find_param(const std::string& name) const;

 private:
  std::string type_name_;
  NodeKind kind_ = NodeKind::kFilter;
  std::string doc_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::vector<ParamSpec> params_;
  Factory factory_;
};

}  // namespace mcdt
