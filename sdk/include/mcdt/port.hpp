#pragma once
/// \file
/// Typed ports: a port's name and message type, written once as a constant and used both
/// in describe() and in process() (the idea of MediaPipe api2's Input<T> / Output<T>).
///
/// \code
///   class Gain : public mcdt::Node {
///    public:
///     static constexpr mcdt::Input<mcdt::Scalar> kIn{"in"};
///     static constexpr mcdt::Output<mcdt::Scalar> kOut{"out"};
///     static mcdt::NodeDescriptor describe() {
///       return mcdt::NodeDescriptor("gain", mcdt::NodeKind::kFilter, "Multiplies a scalar.")
///           .input(kIn, "value to scale")
///           .output(kOut, "scaled value");
///     }
///     mcdt::Status process(mcdt::ProcessContext& ctx) override {
///       const mcdt::Scalar* in = ctx.get(kIn);           // const Scalar*: the type comes from kIn
///       if (!in) return ctx.did_not_run("no input");
///       ctx.emit(kOut, mcdt::Scalar{2 * in->value});     // another type does not compile
///       return mcdt::OkStatus();
///     }
///   };
/// \endcode
///
/// The string forms (`ctx.get<Scalar>("in")`) keep working for plugins written before;
/// either way, reading or emitting on a port the descriptor does not declare makes the
/// run fail with an error naming the node and the port.

#include <string_view>

#include "mcdt/message_type.hpp"

namespace mcdt {

namespace detail {
/// What Input<T> and Output<T> share: the port's name and its message type.
template <class T>
class PortName {
 public:
  using Message = T;
  constexpr explicit PortName(std::string_view name) : name_(name) {}
  constexpr std::string_view name() const { return name_; }

 private:
  std::string_view name_;
};
}  // namespace detail

/// An input port carrying messages of type T.
template <class T>
class Input : public detail::PortName<T> {
 public:
  using detail::PortName<T>::PortName;
};

/// An output port carrying messages of type T.
template <class T>
class Output : public detail::PortName<T> {
 public:
  using detail::PortName<T>::PortName;
};

namespace detail {
/// Blocks template deduction on a parameter, so `emit(kOut, value)` takes T from the
/// port and converts (or refuses) the value.
template <class T>
struct NonDeduced {
  using type = T;
};
template <class T>
using NonDeducedT = typename NonDeduced<T>::type;
}  // namespace detail

}  // namespace mcdt
