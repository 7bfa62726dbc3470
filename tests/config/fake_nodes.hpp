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
        .param({"rate", ParamType::kDouble, 10.0, 0.1, 1000.0, {}, {}, "rate (Hz)"})
        .param({"count", ParamType::kInt, std::int64_t{0}, 0.0, {}, {}, {}, "values to emit"});
  }
};

/// fake_gain: in (trigger), optional bias; out; gain [-10, 10], mode, weights[3], tags, ids.
struct FakeGain : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_gain", NodeKind::kFilter, "Scales.")
        .input<Scalar>("in", "value")
        .optional_input<Scalar>("bias", "added")
        .output<Scalar>("out", "scaled")
        .param({"gain", ParamType::kDouble, 1.0, -10.0, 10.0, {}, {}, "multiplier"})
        .param({"mode", ParamType::kString, std::string("linear"), {}, {}, {"linear", "square"}, {}, "law"})
        .param({"weights", ParamType::kDoubleList, std::vector<double>{1, 1, 1}, 0.0, {}, {}, 3, "weights"})
        .param({"enabled", ParamType::kBool, true, {}, {}, {}, {}, "on/off"})
        .param({"tags", ParamType::kStringList, std::vector<std::string>{}, {}, {}, {}, {}, "labels"})
        .param(ParamSpec::IntList("ids").def({1, 2}).range(0, 100).doc("class ids"));
  }
};

/// fake_required: in; param threshold required.
struct FakeRequired : Nop {
  static NodeDescriptor describe() {
    return NodeDescriptor("fake_required", NodeKind::kFilter, "Needs a threshold.")
        .input<Scalar>("in", "value")
        .output<Scalar>("out", "value")
        .param({"threshold", ParamType::kDouble, std::nullopt, 0.0, 1.0, {}, {}, "score threshold"});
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
        .param({"fx", ParamType::kDouble, 1000.0, 1.0, 1e5, {}, {}, "focal length (px)"})
        .param({"fy", ParamType::kDouble, 1000.0, 1.0, 1e5, {}, {}, "focal length (px)"});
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
