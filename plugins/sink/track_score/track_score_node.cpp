#include "track_score_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>

#include <mcdt/messages/detections.hpp>
#include <mcdt/messages/sim.hpp>
#include <mcdt/messages/track.hpp>

namespace mcdt::nodes {

double TrackScoreNode::RobotScore::rms_2d() const { return samples ? std::sqrt(sum_sq_2d / double(samples)) : NAN; }
double TrackScoreNode::RobotScore::rms_3d() const { return samples ? std::sqrt(sum_sq_3d / double(samples)) : NAN; }
double TrackScoreNode::RobotScore::nees() const { return nees_samples ? sum_nees / double(nees_samples) : NAN; }
double TrackScoreNode::RobotScore::nnd() const { return attempts ? 100.0 * double(positives) / double(attempts) : NAN; }

NodeDescriptor TrackScoreNode::describe() {
  return NodeDescriptor("track_score", NodeKind::kSink,
                        "Scores every robot's fused track against the simulator's truth; prints at the end.")
      .input<Track>("tracks", "fused tracks of the robots, by stamp.robot_id of their producer (queue, fan-in)")
      .optional_input<Detections>("detections", "detector outputs of the robots, for NND (queue, fan-in)")
      .input<GroundTruth>("truth", "the simulator's truth")
      .param(ParamSpec::Double("skip_s").def(0.0).range(0.0, 1e9).doc("ignore track estimates before this time, s"));
}

Status TrackScoreNode::open(const Params& p, const NodeContext&) {
  skip_s_ = p.get<double>("skip_s");
  scores_.clear();
  truth_.clear();
  return OkStatus();
}

Status TrackScoreNode::process(ProcessContext& ctx) {
  if (const Packet g = ctx.input("truth")) {
    const auto* truth = g.get<GroundTruth>();
    if (truth && (truth_.empty() || g.stamp().capture_time > truth_.back().first))
      truth_.emplace_back(g.stamp().capture_time, truth->person_position);
  }
  if (const Packet d = ctx.input("detections")) {
    if (const auto* det = d.get<Detections>()) {
      RobotScore& s = scores_[d.stamp().robot_id];
      ++s.attempts;
      s.positives += det->boxes.empty() ? 0 : 1;
    }
  }
  const Packet tp = ctx.input("tracks");
  const Track* track = tp.get<Track>();
  if (!track) return OkStatus();
  // ekf_decel stamps its tracks with its own robot's id.
  RobotScore& s = scores_[tp.stamp().robot_id];
  if (!track->initialized || seconds(track->time) < skip_s_ || truth_.empty()) return OkStatus();
  auto it = std::lower_bound(truth_.begin(), truth_.end(), track->time,
                             [](const auto& a, TimeNs t) { return a.first < t; });
  if (it == truth_.end()) --it;
  const Eigen::Vector3d e = track->state.head<3>() - it->second;
  if (!e.allFinite()) return InvalidArgument("track state is not finite");
  ++s.samples;
  s.sum_sq_2d += e.head<2>().squaredNorm();
  s.sum_sq_3d += e.squaredNorm();
  Eigen::LDLT<Eigen::Matrix3d> ldlt(track->covariance.topLeftCorner<3, 3>());
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    s.sum_nees += e.dot(ldlt.solve(e));
    ++s.nees_samples;
  }
  return OkStatus();
}

void TrackScoreNode::close() {
  std::printf("\nTracking against the simulator's truth:\n");
  std::printf("  robot  samples  RMS 2D (m)  RMS 3D (m)   NEES  NND (%%)\n");
  for (const auto& [id, s] : scores_)
    std::printf("  %5u  %7llu  %10.3f  %10.3f  %5.2f  %7.1f\n", id, (unsigned long long)s.samples, s.rms_2d(),
                s.rms_3d(), s.nees(), s.nnd());
  std::fflush(stdout);
}

}  // namespace mcdt::nodes
