#pragma once

#include <map>
#include <memory>
#include <optional>

#include <mcdt/descriptor.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/frame.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/node.hpp>
#include <mcdt/vision/render.hpp>

namespace mcdt::sim {

/// Renders the simulated world into camera images (sdk vision/render.hpp): per
/// mcdt.sim.View, the ground, sky and the person seen from the view's true pose with the
/// robot's CameraInfo (intrinsics and mount), as an mcdt::Frame with the view's stamp.
/// Image-based pipelines (hog_people, opencv_dnn via DetectorNode) then run on the
/// simulated world.
///
///   - name: camera
///     plugin: sim_camera
///     params: {seed: 1, sprite: auto}
///     inputs:
///       view: {from: world/sim.view, accept: own}
///       camera: {from: world/sim.camera, accept: own}
class SimCameraNode : public Node {
 public:
  // Ports (port.hpp): declared in describe(), read and written in process().
  static constexpr Input<SimulatedView> kView{"view"};
  static constexpr Input<CameraInfo> kCamera{"camera"};
  static constexpr Output<Frame> kImage{"image"};
  static constexpr Output<CameraInfo> kCameraOut{"camera_out"};
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;

  /// The intrinsics a frame is rendered with (CameraInfo's, scaled / overridden).
  static geometry::CameraIntrinsics output_intrinsics(const geometry::CameraIntrinsics& in, double scale, int width,
                                                      int height);
  const vision::SceneRenderer& renderer() const { return *renderer_; }

 private:
  std::optional<vision::SceneRenderer> renderer_;
  double scale_ = 1.0;
  int width_ = 0, height_ = 0;
  std::map<std::uint32_t, bool> camera_sent_;
  std::map<std::uint32_t, TimeNs> last_render_;
  TimeNs min_period_{0};
};

}  // namespace mcdt::sim
