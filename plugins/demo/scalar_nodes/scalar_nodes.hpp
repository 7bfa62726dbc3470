#pragma once
// Demo nodes on mcdt::Scalar: the smallest complete plugin, used by the quick start,
// the CLI tests and the engine benchmarks.

#include <cstdint>
#include <cstdio>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/scalar.hpp>
#include <mcdt/node.hpp>

namespace mcdt::demo {

/// Emits start, start+step, ... on every clock tick; ends after `count` values (0 = never).
///
///   - name: ticker
///     plugin: counter_source
///     tick_hz: 10
///     params: {start: 0, step: 1, count: 100}
class CounterSource : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Output<Scalar> kOut{"out"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  double next_ = 0.0;
  double step_ = 1.0;
  std::int64_t remaining_ = 0;
  bool unbounded_ = true;
};

/// out = gain * in + offset.
///
///   - name: gain
///     plugin: gain
///     params: {gain: 2.0}
///     inputs: {in: ticker.out}
class Gain : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Scalar> kIn{"in"};
  static constexpr Output<Scalar> kOut{"out"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

 private:
  double gain_ = 1.0;
  double offset_ = 0.0;
};

/// Prints every value it receives (or only counts them when quiet) and keeps a sum.
///
///   - name: printer
///     plugin: scalar_printer
///     params: {quiet: false}
///     inputs: {in: gain.out}
class ScalarPrinter : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<Scalar> kIn{"in"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

 private:
  std::string name_;
  bool quiet_ = false;
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
};

}  // namespace mcdt::demo
