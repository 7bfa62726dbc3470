#include "sim_world_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <mcdt/log.hpp>
#include <mcdt/geometry/pinhole.hpp>
#include <mcdt/messages/camera_info.hpp>
#include <mcdt/messages/command.hpp>
#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/sim.hpp>

namespace mcdt::sim {

namespace {

Eigen::Vector3d vec3(const Params& p, const char* name) {
  const auto& v = p.get<std::vector<double>>(name);
  return {v[0], v[1], v[2]};
}

}  // namespace

NodeDescriptor SimWorldNode::describe() {
  return NodeDescriptor("sim_world", NodeKind::kSource,
                        "Simulated person and drones: per robot a reported self-pose and the camera's "
                        "view of the person (true box); ground truth for evaluation.")
      .optional_input(kCommands, "velocity and yaw-rate commands, by stamp.robot_id")
      .output(kView, "per robot and tick: the person's true box in that camera")
      .output(kPose, "per robot and tick: reported self-pose with its covariance")
      .output(kCamera, "per robot, once: intrinsics and mount")
      .output(kTruth, "per tick: the person and every robot's true pose and bias")
      .param(ParamSpec::String("scenario").def("stationary").one_of({"stationary", "square", "random_walk"})
          .doc("how the person moves"))
      .param(ParamSpec::Double("person_speed").def(1.0).range(0.0, 5.0)
          .doc("walking speed, m/s (square, random_walk)"))
      .param(ParamSpec::Double("square_side").def(3.0).range(0.1, 100.0).doc("side of the north-aligned square, m"))
      .param(ParamSpec::Double("turn_interval").def(4.0).range(0.1, 600.0)
          .doc("random walk: mean time between turns, s"))
      .param(ParamSpec::Double("person_height_mean").def(1.69).range(0.5, 2.5)
          .doc("mean of the height prior the person is drawn from, m"))
      .param(ParamSpec::Double("person_height_std").def(0.10).range(0.0, 0.5).doc("stddev of that prior, m"))
      .param(ParamSpec::Double("person_width").def(0.45).range(0.1, 1.5)
          .doc("shoulder width used for the box width, m"))
      .param(ParamSpec::DoubleList("robot_ids").def({1, 2}).range(1.0, 1e6)
          .doc("ids of the simulated robots (match the fleet's robot ids)"))
      .param(ParamSpec::DoubleList("publish_robot_ids").def(std::vector<double>{}).range(1.0, 1e6)
          .doc("publish views, poses and cameras of these robots only (empty: all); the others are still "
               "simulated, so every robot's biases and noise draws are those of the whole fleet's run "
               "(one robot per process, docs/distributed.md)"))
      .param(ParamSpec::Double("epoch_unix_s").def(0.0).range(0.0, 1e11)
          .doc("realtime: the scenario's t = 0 as a UNIX time, s (0: the first tick). Processes "
               "sharing it see the person at the same place at the same time"))
      .param(ParamSpec::Double("formation_distance").def(8.0).range(1.0, 200.0)
          .doc("initial horizontal distance to the person, m"))
      .param(ParamSpec::Double("formation_altitude").def(8.0).range(1.0, 200.0).doc("initial altitude, m"))
      .param(ParamSpec::Double("start_bearing_deg").def(180.0).range(-360.0, 360.0)
          .doc("bearing of the first robot from the person, deg (0 = east)"))
      .param(ParamSpec::Double("start_spacing_deg").def(90.0).range(0.0, 360.0)
          .doc("bearing between consecutive robots, deg"))
      .param(ParamSpec::Double("image_width").def(2040).range(16, 20000).doc("camera width, px"))
      .param(ParamSpec::Double("image_height").def(1086).range(16, 20000).doc("camera height, px"))
      .param(ParamSpec::Double("fx").def(1470.33).range(1.0, 1e5).doc("focal length x, px"))
      .param(ParamSpec::Double("fy").def(1470.33).range(1.0, 1e5).doc("focal length y, px"))
      .param(ParamSpec::Double("cx").def(1020.5).range(0.0, 20000).doc("principal point x, px"))
      .param(ParamSpec::Double("cy").def(543.5).range(0.0, 20000).doc("principal point y, px"))
      .param(ParamSpec::DoubleList("distortion").def({0, 0, 0, 0, 0}).range(-10.0, 10.0).length(5)
          .doc("OpenCV k1, k2, p1, p2, k3"))
      .param(ParamSpec::Double("mount_pitch_deg").def(45.0).range(0.0, 90.0)
          .doc("camera pitched down from the body's forward axis, deg"))
      .param(ParamSpec::DoubleList("mount_offset").def({0.18, 0.0, -0.07}).range(-5.0, 5.0).length(3)
          .doc("camera centre in the body (FLU), m"))
      .param(ParamSpec::Double("velocity_time_constant").def(0.5).range(0.01, 10.0)
          .doc("flight: velocity loop lag, s"))
      .param(ParamSpec::Double("max_speed").def(3.0).range(0.1, 30.0).doc("flight: speed limit per axis, m/s"))
      .param(ParamSpec::Double("max_yaw_rate").def(1.0).range(0.01, 10.0).doc("flight: yaw-rate limit, rad/s"))
      .param(ParamSpec::DoubleList("max_acceleration").def({0.0, 0.0, 0.0}).range(0.0, 100.0).length(3)
          .doc("flight: acceleration limit x, y, z, m/s^2 (0: none)"))
      .param(ParamSpec::DoubleList("bias_initial_variance").def({0.5, 0.5, 1.0}).range(0.0, 100.0).length(3)
          .doc("initial self-position bias variance, m^2"))
      .param(ParamSpec::DoubleList("bias_walk_variance").def({0.002, 0.002, 0.002}).range(0.0, 10.0).length(3)
          .doc("bias random walk, m^2/s"))
      .param(ParamSpec::DoubleList("position_variance").def({0.06, 0.06, 0.01}).range(0.0, 100.0).length(3)
          .doc("self-position noise, reported and drawn, m^2"))
      .param(ParamSpec::DoubleList("attitude_variance").def({1e-4, 1e-4, 1e-4}).range(0.0, 1.0).length(3)
          .doc("attitude noise, reported and drawn, rad^2"))
      .param(ParamSpec::String("record_flight").def(std::string())
          .doc("write every robot's true pose per tick to this CSV at the end (empty: no)"))
      .param(ParamSpec::String("replay_flight").def(std::string())
          .doc("fly this recorded CSV instead of following the commands (empty: fly)"))
      .param({"occlusions", ParamType::kDoubleList, std::vector<double>{}, 0.0, 1e9, {}, {},
              "the person hidden from cameras: triples [start_s, end_s, robot_id (0: all)], s since the start"});
}

Status SimWorldNode::open(const Params& p, const NodeContext& context) {
  PersonMotionParams motion;
  motion.scenario = p.get<std::string>("scenario");
  motion.speed = p.get<double>("person_speed");
  motion.square_side = p.get<double>("square_side");
  motion.turn_interval = p.get<double>("turn_interval");
  // Independent streams: the person's path, the biases and the pose noise do not shift
  // when another part of the run draws more or fewer numbers (paired ablations).
  std::seed_seq seq_person{context.seed, std::uint64_t{1}}, seq_bias{context.seed, std::uint64_t{2}},
      seq_noise{context.seed, std::uint64_t{3}};
  std::mt19937_64 person_rng(seq_person);
  bias_rng_.seed(seq_bias);
  noise_rng_.seed(seq_noise);
  auto person = PersonMotion::create(motion, person_rng());
  if (!person) return person.status();
  person_ = std::make_unique<PersonMotion>(std::move(*person));

  std::normal_distribution<double> height(p.get<double>("person_height_mean"), p.get<double>("person_height_std"));
  person_height_ = std::max(0.5, height(person_rng));
  person_width_ = p.get<double>("person_width");

  intrinsics_.width = static_cast<int>(p.get<double>("image_width"));
  intrinsics_.height = static_cast<int>(p.get<double>("image_height"));
  intrinsics_.fx = p.get<double>("fx");
  intrinsics_.fy = p.get<double>("fy");
  intrinsics_.cx = p.get<double>("cx");
  intrinsics_.cy = p.get<double>("cy");
  const auto& d = p.get<std::vector<double>>("distortion");
  intrinsics_.k1 = d[0], intrinsics_.k2 = d[1], intrinsics_.p1 = d[2], intrinsics_.p2 = d[3], intrinsics_.k3 = d[4];
  MCDT_RETURN_IF_ERROR(intrinsics_.validate().with_context("camera"));
  mount_ = geometry::CameraMount::pitched_down(p.get<double>("mount_pitch_deg") * M_PI / 180.0, vec3(p, "mount_offset"));

  FlightParams flight{p.get<double>("velocity_time_constant"), p.get<double>("max_speed"), p.get<double>("max_yaw_rate"),
                      vec3(p, "max_acceleration")};
  SelfPoseErrorParams error{vec3(p, "bias_initial_variance"), vec3(p, "bias_walk_variance"),
                            vec3(p, "position_variance"), vec3(p, "attitude_variance")};
  const auto& ids = p.get<std::vector<double>>("robot_ids");
  if (ids.empty()) return InvalidArgument("robot_ids is empty: simulate at least one robot");
  const double dist = p.get<double>("formation_distance"), alt = p.get<double>("formation_altitude");
  const double bearing0 = p.get<double>("start_bearing_deg") * M_PI / 180.0;
  const double spacing = p.get<double>("start_spacing_deg") * M_PI / 180.0;
  robots_.clear();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != std::floor(ids[i])) return InvalidArgument("robot_ids must be integers");
    for (std::size_t j = 0; j < i; ++j)
      if (ids[j] == ids[i]) return InvalidArgument("robot_ids has " + std::to_string(int(ids[i])) + " twice");
    const double b = bearing0 + spacing * static_cast<double>(i);
    geometry::Pose start;
    start.position = Eigen::Vector3d(motion.start.x() + dist * std::cos(b), motion.start.y() + dist * std::sin(b), alt);
    start.rpy = Eigen::Vector3d(0, 0, std::remainder(b + M_PI, 2 * M_PI));  // facing the person
    robots_.emplace_back(static_cast<std::uint32_t>(ids[i]), start, flight, error, bias_rng_);
  }
  auto occlusions = OcclusionSchedule::from_triples(p.get<std::vector<double>>("occlusions"));
  if (!occlusions) return occlusions.status();
  occlusions_ = std::move(*occlusions);
  started_ = false;
  publish_ids_.clear();
  for (double id : p.get<std::vector<double>>("publish_robot_ids")) {
    const bool simulated = std::any_of(robots_.begin(), robots_.end(), [&](const SimulatedRobot& r) { return r.id() == id; });
    if (!simulated) return InvalidArgument("publish_robot_ids has " + std::to_string(id) + ", which is not in robot_ids");
    publish_ids_.push_back(static_cast<std::uint32_t>(id));
  }
  epoch_unix_s_ = p.get<double>("epoch_unix_s");
  if (epoch_unix_s_ > 0 && context.deterministic)
    return InvalidArgument("epoch_unix_s is for realtime runs; deterministic time starts at 0");
  record_path_ = p.get<std::string>("record_flight");
  replay_.reset();
  if (const std::string& replay = p.get<std::string>("replay_flight"); !replay.empty()) {
    auto log = FlightLog::read(replay);
    if (!log) return log.status().with_context("replay_flight");
    for (const auto& r : robots_)
      if (!log->has_robot(r.id()))
        return InvalidArgument("replay_flight " + replay + " has no rows for robot " + std::to_string(r.id()));
    replay_ = std::move(*log);
  }
  return OkStatus();
}

void SimWorldNode::close() {
  if (record_path_.empty()) return;
  if (Status st = record_.write(record_path_); !st.ok()) mcdt::log(mcdt::LogLevel::kError, "sim_world: " + st.message());
}

bool SimWorldNode::publishes(std::uint32_t id) const {
  return publish_ids_.empty() || std::find(publish_ids_.begin(), publish_ids_.end(), id) != publish_ids_.end();
}

double SimWorldNode::seconds_since_epoch() const {
  if (epoch_unix_s_ <= 0) return 0.0;
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return std::max(0.0, now - epoch_unix_s_);
}

void SimWorldNode::catch_up_with_epoch() {
  // In steps no longer than a 40 Hz tick: the random walk turns at its own times.
  for (double left = seconds_since_epoch(); left > 0; left -= 0.025) person_->step(std::min(left, 0.025));
}

Status SimWorldNode::process(ProcessContext& ctx) {
  if (!ctx.is_tick()) {
    const ControlCommand* cmd = ctx.get(kCommands);
    if (!cmd) return ctx.did_not_run("no command");
    for (auto& r : robots_)
      if (r.id() == ctx.stamp().robot_id) r.command(*cmd);
    return OkStatus();
  }
  const double dt = started_ ? seconds(ctx.now() - last_tick_) : 0.0;
  if (dt < 0) return InvalidArgument("clock went backwards");
  last_tick_ = ctx.now();
  if (!started_) first_tick_ = ctx.now();
  if (started_)
    person_->step(dt);
  else
    catch_up_with_epoch();
  for (auto& r : robots_) {
    r.step(dt, bias_rng_);
    if (replay_) r.set_pose(replay_->at(r.id(), ctx.now()));
    if (!record_path_.empty()) record_.add(ctx.now(), r.id(), r.true_pose());
  }
  if (!started_) {
    for (const auto& r : robots_)
      if (publishes(r.id())) ctx.emit(kCamera, CameraInfo{"cam" + std::to_string(r.id()), intrinsics_, mount_},
               Stamp{ctx.now(), 0, r.id()});
    started_ = true;
  }
  publish(ctx);
  return OkStatus();
}

void SimWorldNode::publish(ProcessContext& ctx) {
  const Eigen::Vector3d centroid(person_->position().x(), person_->position().y(), person_height_ / 2);
  GroundTruth truth;
  truth.person_position = centroid;
  truth.person_velocity = Eigen::Vector3d(person_->velocity().x(), person_->velocity().y(), 0);
  truth.person_height = person_height_;
  const std::uint64_t seq = ctx.stamp().sequence;
  for (const auto& r : robots_) {
    if (!publishes(r.id())) {
      (void)r.reported_pose(noise_rng_);  // drawn anyway: the published robots' noise stays the fleet run's
      truth.robots.push_back({r.id(), r.true_pose(), r.bias()});
      continue;
    }
    const Stamp stamp{ctx.now(), seq, r.id()};
    ctx.emit(kPose, r.reported_pose(noise_rng_), stamp);

    SimulatedView view;
    view.image_width = intrinsics_.width;
    view.image_height = intrinsics_.height;
    view.person_position = centroid;
    view.true_pose = r.true_pose();
    // The box spans the projections of head and feet, and of the shoulders seen
    // side-on from this camera (perpendicular to the horizontal viewing direction).
    const Eigen::Vector3d cam = geometry::camera_in_world(r.true_pose(), mount_).t;
    Eigen::Vector3d side(-(centroid.y() - cam.y()), centroid.x() - cam.x(), 0);
    side = side.norm() > 1e-9 ? side.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d pts[4] = {centroid + Eigen::Vector3d(0, 0, person_height_ / 2),
                                    centroid - Eigen::Vector3d(0, 0, person_height_ / 2),
                                    centroid + side * person_width_ / 2, centroid - side * person_width_ / 2};
    bool in_front = true;
    double u[4] = {0, 0, 0, 0}, v[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      auto proj = geometry::project_world_point(intrinsics_, r.true_pose(), mount_, pts[i]);
      if (!proj) {
        in_front = false;
        break;
      }
      u[i] = proj->pixel.x();
      v[i] = proj->pixel.y();
    }
    view.person_in_front = in_front;
    view.person_occluded = occlusions_.hidden(seconds(ctx.now() - first_tick_), r.id());
    if (in_front) {
      view.person_box.top = v[0];
      view.person_box.bottom = v[1];
      const double cu = 0.5 * (u[0] + u[1]);
      const double half_w = 0.5 * std::abs(u[2] - u[3]);
      view.person_box.left = cu - half_w;
      view.person_box.right = cu + half_w;
    }
    ctx.emit(kView, std::move(view), stamp);
    truth.robots.push_back({r.id(), r.true_pose(), r.bias()});
  }
  ctx.emit(kTruth, std::move(truth), Stamp{ctx.now(), seq, 0});
}

}  // namespace mcdt::sim
