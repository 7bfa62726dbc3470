#pragma once

#include <memory>
#include <optional>
#include <string>
#include <random>
#include <vector>

#include <mcdt/descriptor.hpp>
#include <mcdt/geometry/camera_intrinsics.hpp>
#include <mcdt/geometry/frames.hpp>
#include <mcdt/node.hpp>

#include "flight_log.hpp"
#include "person_motion.hpp"
#include "robot_model.hpp"

namespace mcdt::sim {

/// The simulated world: one person and N drones with cameras and imperfect self-poses.
///
/// On every clock tick (set tick_hz to the camera rate, 40 Hz in the paper) it advances
/// the person and the drones and publishes, for every robot r (stamp.robot_id = r), its
/// reported self-pose and what its camera sees (the person's true box, no pixels); once,
/// each robot's CameraInfo; and the ground truth. Commands from the robots' controllers
/// (fan-in, by stamp.robot_id) steer the drones.
///
///   - name: sim
///     plugin: sim_world
///     tick_hz: 40
///     params: {scenario: square, robot_ids: [1, 2]}
///     inputs:
///       commands: {from: "*/controller.command", policy: queue, size: 64, feedback: true}
///
/// `record_flight` writes every robot's true pose per tick to a CSV at close;
/// `replay_flight` flies a recorded flight instead of following the commands (the
/// paper's offline datasets re-ran the estimation on the online flight's data).
class SimWorldNode : public Node {
 public:
  static NodeDescriptor describe();
  Status open(const Params& params, const NodeContext& context) override;
  Status process(ProcessContext& ctx) override;
  void close() override;

 private:
  void publish(ProcessContext& ctx);
  bool publishes(std::uint32_t robot_id) const;
  /// How far the scenario is past epoch_unix_s now (0 without an epoch).
  double seconds_since_epoch() const;
  /// First tick: the person walks to where the scenario is at this time.
  void catch_up_with_epoch();

  std::unique_ptr<PersonMotion> person_;
  double person_height_ = 1.69;
  double person_width_ = 0.45;
  std::vector<SimulatedRobot> robots_;
  geometry::CameraIntrinsics intrinsics_;
  geometry::CameraMount mount_;
  std::mt19937_64 bias_rng_, noise_rng_;
  std::optional<FlightLog> replay_;
  std::string record_path_;
  FlightLog record_;
  std::vector<std::uint32_t> publish_ids_;
  double epoch_unix_s_ = 0;
  TimeNs last_tick_ = 0;
  bool started_ = false;
};

}  // namespace mcdt::sim
