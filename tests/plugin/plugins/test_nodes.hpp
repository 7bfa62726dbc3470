#pragma once
// Small nodes shared by the test plugins.
#include <stdexcept>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/scalar.hpp>
#include <mcdt/node.hpp>

namespace mcdt_test {

/// Emits its tick count on "out".
class TestSource : public mcdt::Node {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("test_source", mcdt::NodeKind::kSource, "Emits a counter.")
        .output<mcdt::Scalar>("out", "counter")
        .param(mcdt::ParamSpec::Double("start").def(0.0).doc("first value"));
  }
  mcdt::Status process(mcdt::ProcessContext& ctx) override {
    ctx.emit("out", mcdt::Scalar{n_++});
    return mcdt::OkStatus();
  }

 private:
  double n_ = 0;
};

/// process() throws: the GuardedNode wrapper must turn it into a Status.
class TestThrower : public mcdt::Node {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("test_thrower", mcdt::NodeKind::kFilter, "Throws from process().")
        .input<mcdt::Scalar>("in", "anything");
  }
  mcdt::Status process(mcdt::ProcessContext&) override { throw std::runtime_error("boom from test_thrower"); }
};

/// process() throws something that is not a std::exception.
class TestThrowerInt : public mcdt::Node {
 public:
  static mcdt::NodeDescriptor describe() {
    return mcdt::NodeDescriptor("test_thrower_int", mcdt::NodeKind::kFilter, "Throws an int.")
        .input<mcdt::Scalar>("in", "anything");
  }
  mcdt::Status process(mcdt::ProcessContext&) override { throw 42; }
};

}  // namespace mcdt_test
