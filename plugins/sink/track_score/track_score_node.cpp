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
      .input(kTracks, "fused tracks of the robots, by stamp.robot_id of their producer (queue, fan-in)")
      .optional_input(kDetections, "detector outputs of the robots, for NND (queue, fan-in)")
      .input(kTruth, "the simulator's truth")
      .param(ParamSpec::Double("skip_s").def(0.0).range(0.0, 1e9).doc("ignore track estimates before this time, s"))
      .param(param_double("false_track_distance_m", 2.0, 0.0, 1e6,
                 "a track confirmed farther than this from the truth is a false track, m"))
      .param(param_double("reacquire_after_s", -1.0, -1.0, 1e9,
                 "report the time from this instant (an occlusion's end) to the first confirmed update after it, "
                 "s (-1: not reported)"));
}

Status TrackScoreNode::open(const Params& p, const NodeContext&) {
  skip_s_ = p.get<double>("skip_s");
  event_options_ = {};
  event_options_.false_track_distance = p.get<double>("false_track_distance_m");
  if (const double r = p.get<double>("reacquire_after_s"); r >= 0) event_options_.reacquire_after_s = r;
  scores_.clear();
  truth_.clear();
  return OkStatus();
}

TrackScoreNode::RobotScore& TrackScoreNode::robot(std::uint32_t id) {
  auto it = scores_.find(id);
  if (it == scores_.end()) {
    RobotScore fresh;
    fresh.events = eval::TrackEventCounter(event_options_);
    it = scores_.emplace(id, fresh).first;
  }
  return it->second;
}

Status TrackScoreNode::process(ProcessContext& ctx) {
  if (const Packet g = ctx.input(kTruth)) {
    const auto* truth = g.get<GroundTruth>();
    if (truth && (truth_.empty() || g.stamp().capture_time > truth_.back().first))
      truth_.emplace_back(g.stamp().capture_time, truth->person_position);
  }
  if (const Packet d = ctx.input(kDetections)) {
    if (const auto* det = d.get<Detections>()) {
      RobotScore& s = robot(d.stamp().robot_id);
      ++s.attempts;
      s.positives += det->boxes.empty() ? 0 : 1;
    }
  }
  const Packet tp = ctx.input(kTracks);
  const Track* track = tp.get<Track>();
  if (!track) return OkStatus();
  // ekf_decel stamps its tracks with its own robot's id.
  RobotScore& s = robot(tp.stamp().robot_id);
  auto it = std::lower_bound(truth_.begin(), truth_.end(), track->time,
                             [](const auto& a, TimeNs t) { return a.first < t; });
  if (it == truth_.end() && !truth_.empty()) --it;
  s.events.add(*track, truth_.empty() ? std::nullopt : std::optional<Eigen::Vector3d>(it->second));
  if (!track->initialized || seconds(track->time) < skip_s_ || truth_.empty()) return OkStatus();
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
  std::printf("Track life (confirmed: M of N agreeing frames on the ground; false: median error > %.1f m):\n",
              event_options_.false_track_distance);
  std::printf("  robot  first confirmed (s)  confirmations  deletions  false  search (s)  re-acquired (s)\n");
  for (const auto& [id, s] : scores_) {
    const eval::TrackEvents e = s.events.events();
    std::printf("  %5u  %19s  %13llu  %9llu  %5llu  %10.1f  %15s\n", id,
                e.first_confirmed_s ? std::to_string(*e.first_confirmed_s).substr(0, 6).c_str() : "never",
                (unsigned long long)e.confirmations, (unsigned long long)e.deletions,
                (unsigned long long)e.false_tracks, e.search_s,
                !event_options_.reacquire_after_s ? "-"
                : e.reacquired_s                  ? std::to_string(*e.reacquired_s).substr(0, 6).c_str()
                                                  : "never");
  }
  std::fflush(stdout);
}

}  // namespace mcdt::nodes
