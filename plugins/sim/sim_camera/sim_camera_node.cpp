#include "sim_camera_node.hpp"

#include <cmath>

#include <mcdt/messages/frame.hpp>
#include <mcdt/messages/sim.hpp>

namespace mcdt::sim {

NodeDescriptor SimCameraNode::describe() {
  return NodeDescriptor("sim_camera", NodeKind::kSource,
                        "Renders the simulated world (textured ground, sky, a vtest.avi pedestrian at the true "
                        "person's place) into camera frames, one per mcdt.sim.View.")
      .input(kView, "the robot's true pose and the person (trigger)")
      .input(kCamera, "intrinsics and mount of that robot's camera (latest)")
      .output(kImage, "the rendered BGR8 frame, the view's stamp")
      .output(kCameraOut, "the camera info the frames were rendered with (once per robot; differs from the "
                          "input's only with scale / width / height)")
      .param(ParamSpec::Double("scale").def(1.0).range(0.05, 8.0)
          .doc("resolution factor on the CameraInfo's size and intrinsics (2: 2040x1086 -> 4080x2172)"))
      .param(ParamSpec::Int("width").def(0).range(0.0, 20000.0)
          .doc("output width, px (0: from scale); with height, intrinsics scaled by width / input width"))
      .param(ParamSpec::Int("height").def(0).range(0.0, 20000.0)
          .doc("output height, px (0: from scale); principal point kept at the same relative place"))
      .param(ParamSpec::Int("seed").def(1).range(0.0, 1e15).doc("ground texture seed"))
      .param(ParamSpec::String("sprite").def("auto").one_of({"auto", "vtest0", "vtest1", "silhouette"})
          .doc("person picture: vtest.avi walkers (Debian opencv-doc), or a drawn silhouette"))
      .param(ParamSpec::Double("max_rate_hz").def(0.0).range(0.0, 1000.0)
          .doc("render at most this often per robot, by capture time (0: every view); skipped views are "
               "did_not_run"))
      .param(ParamSpec::String("vtest_path").def(std::string())
          .doc("vtest.avi location (empty: $MCDT_VTEST_AVI or Debian's)"));
}

geometry::CameraIntrinsics SimCameraNode::output_intrinsics(const geometry::CameraIntrinsics& in, double scale,
                                                            int width, int height) {
  double sx = scale, sy = scale;
  if (width > 0 && height > 0) {
    sx = double(width) / in.width;
    sy = double(height) / in.height;
  }
  geometry::CameraIntrinsics K = in;
  K.width = width > 0 && height > 0 ? width : int(std::lround(in.width * sx));
  K.height = width > 0 && height > 0 ? height : int(std::lround(in.height * sy));
  K.fx = in.fx * sx;
  K.fy = in.fy * sy;
  // Pixel centres at integers: the edge at -0.5 stays at -0.5.
  K.cx = (in.cx + 0.5) * sx - 0.5;
  K.cy = (in.cy + 0.5) * sy - 0.5;
  return K;
}

Status SimCameraNode::open(const Params& p, const NodeContext&) {
  scale_ = p.get<double>("scale");
  width_ = int(p.get<std::int64_t>("width"));
  height_ = int(p.get<std::int64_t>("height"));
  if ((width_ > 0) != (height_ > 0)) return InvalidArgument("set both width and height, or neither");
  auto sprite = vision::parse_person_sprite(p.get<std::string>("sprite"));
  if (!sprite) return sprite.status();
  vision::SceneRenderer::Options o;
  o.ground.seed = std::uint64_t(p.get<std::int64_t>("seed"));
  o.sprite = *sprite;
  o.vtest_path = p.get<std::string>("vtest_path");
  auto r = vision::SceneRenderer::create(o);
  if (!r) return r.status().with_context("sim_camera");
  renderer_.emplace(std::move(*r));
  camera_sent_.clear();
  last_render_.clear();
  min_period_ = p.get<double>("max_rate_hz") > 0 ? from_seconds(1.0 / p.get<double>("max_rate_hz")) : TimeNs{0};
  return OkStatus();
}

Status SimCameraNode::process(ProcessContext& ctx) {
  const SimulatedView* view = ctx.get(kView);
  const CameraInfo* cam = ctx.get(kCamera);
  if (!view) return ctx.did_not_run("sim_camera: no view");
  if (!cam) return ctx.did_not_run("sim_camera: no camera info yet on 'camera'");
  const std::uint32_t robot = ctx.stamp().robot_id;
  if (min_period_ > TimeNs{0}) {
    auto it = last_render_.find(robot);
    // 1 us slack so a 40 Hz view stream sampled at 20 Hz takes every other frame.
    if (it != last_render_.end() && ctx.stamp().capture_time - it->second + TimeNs{1000} < min_period_)
      return ctx.did_not_run("sim_camera: max_rate_hz");
    last_render_[robot] = ctx.stamp().capture_time;
  }
  CameraInfo out_cam = *cam;
  out_cam.intrinsics = output_intrinsics(cam->intrinsics, scale_, width_, height_);
  // The person: feet under the true centroid, height twice the centroid's (sim_world
  // puts the centroid at half the person's height).
  vision::RenderPerson person;
  person.feet = Eigen::Vector3d(view->person_position.x(), view->person_position.y(), 0);
  person.height = 2 * view->person_position.z();
  auto img = renderer_->render(out_cam.intrinsics, view->true_pose, cam->mount, &person);
  if (!img) return img.status().with_context("sim_camera");
  if (!camera_sent_[robot]) {
    ctx.emit(kCameraOut, out_cam);
    camera_sent_[robot] = true;
  }
  ctx.emit(kImage, Frame{std::move(img->image), "bgr8", cam->camera_id});
  return OkStatus();
}

}  // namespace mcdt::sim
