#pragma once
// Node types for the YAML tests, registered with PluginRegistry::add_static: typed ports
// and parameters, no behaviour.
#include <mcdt/messages/scalar.hpp>
#include <mcdt/plugin.hpp>

namespace config_test {
struct Blob {
  int n = 0;
};
}  // namespace config_test
MCDT_DECLARE_MESSAGE(config_test::Blob, "test.Blob", 1);

namespace config_test {

using namespace mcdt;

struct Nop : Node {
  Status process(ProcessContext&) override { return OkStatus(); }
};

/// fake_source: output out (Scalar); params rate [0.1, 1000], count >= 0.
struct FakeSource : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_source", NodeKind::kSource, "Scalar source.")
        .output<Scalar>("out", "values")
        .param(ParamSpec::Double("rate").def(10.0).range(0.1, 1000.0).doc("rate (Hz)"))
        .param(ParamSpec::Int("count").def(0).at_least(0.0).doc("values to emit"));
  }
};

/// fake_gain: in (trigger), optional bias; out; gain [-10, 10], mode, weights[3], tags, ids.
struct FakeGain : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_gain", NodeKind::kFilter, "Scales.")
        .input<Scalar>("in", "value")
        .optional_input<Scalar>("bias", "added")
        .output<Scalar>("out", "scaled")
        .param(ParamSpec::Double("gain").def(1.0).range(-10.0, 10.0).doc("multiplier"))
        .param(ParamSpec::String("mode").def("linear").one_of({"linear", "square"}).doc("law"))
        .param(ParamSpec::DoubleList("weights").def({1, 1, 1}).at_least(0.0).length(3).doc("weights"))
        .param(ParamSpec::Bool("enabled").def(true).doc("on/off"))
        .param(ParamSpec::StringList("tags").def(std::vector<std::string>{}).doc("labels"))
        .param(ParamSpec::IntList("ids").def({1, 2}).range(0, 100).doc("class ids"));
  }
};

/// fake_required: in; param threshold required.
struct FakeRequired : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_required", NodeKind::kFilter, "Needs a threshold.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value")
        .param(ParamSpec::Double("threshold").range(0.0, 1.0).doc("score threshold"));
  }
};

/// fake_sink: in (Scalar).
struct FakeSink : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_sink", NodeKind::kSink, "Consumes.").input<Scalar>("in", "values");
  }
};

/// fake_blob_source: out (test.Blob/1).
struct FakeBlobSource : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_blob_source", NodeKind::kSource, "Blobs.").output<Blob>("out", "blobs");
  }
};

/// fake_fuse: meas (trigger), roi (latest); out. For feedback loops.
struct FakeFuse : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_fuse", NodeKind::kTracker, "Fuses.")
        .input<Scalar>("meas", "measurements")
        .input<Scalar>("roi", "region")
        .output<Scalar>("out", "fused");
  }
};

/// fake_camera: out; fx, fy > 0.
struct FakeCamera : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_camera", NodeKind::kSource, "Camera.")
        .output<Scalar>("frame", "frames")
        .param(ParamSpec::Double("fx").def(1000.0).range(1.0, 1e5).doc("focal length (px)"))
        .param(ParamSpec::Double("fy").def(1000.0).range(1.0, 1e5).doc("focal length (px)"));
  }
};

inline PluginManifest fake_manifest() {
  PluginManifest m{"fake", "config test nodes", {}};
  PluginBuilder b(m);
  b.add<FakeSource>().add<FakeGain>().add<FakeRequired>().add<FakeSink>().add<FakeBlobSource>().add<FakeFuse>()
      .add<FakeCamera>();
  return m;
}

}  // namespace config_test
