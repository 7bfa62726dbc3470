#include "mcdt/eval/run_recorder.hpp"

#include <algorithm>
#include <map>

#include "mcdt/engine.hpp"
#include "mcdt/messages/detections.hpp"
#include "mcdt/messages/sim.hpp"
#include "mcdt/messages/track.hpp"

namespace mcdt::eval {

Status RunRecorder::attach(Engine& engine, const std::vector<std::string>& robots, const RecorderPorts& ports) {
  robots_ = robots;
  attempts_.assign(robots.size(), 0);
  positives_.assign(robots.size(), 0);
  MCDT_RETURN_IF_ERROR(engine.subscribe(ports.truth, [this](const Packet& p) {
    const auto* g = p.get<GroundTruth>();
    if (!g) return;
    truth_.emplace_back(p.stamp().capture_time, g->person_position);
    for (const auto& r : g->robots) {
      auto it = std::find_if(paths_.begin(), paths_.end(), [&](const RobotPath& q) { return q.id == r.id; });
      if (it == paths_.end()) it = paths_.insert(paths_.end(), RobotPath{r.id, {}, {}, {}});
      it->time.push_back(seconds(p.stamp().capture_time));
      it->position.push_back(r.true_pose.position);
      it->yaw.push_back(r.true_pose.rpy.z());
    }
  }));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    MCDT_RETURN_IF_ERROR(engine.subscribe(robots[i] + "/" + ports.track, [this, i](const Packet& p) {
      const auto* t = p.get<Track>();
      if (!t || !t->initialized) return;
      estimates_.push_back({seconds(t->time), int(i), t->state.head<3>(), t->covariance.topLeftCorner<3, 3>()});
    }));
    MCDT_RETURN_IF_ERROR(engine.subscribe(robots[i] + "/" + ports.detections, [this, i](const Packet& p) {
      const auto* d = p.get<Detections>();
      if (!d) return;
      ++attempts_[i];
      if (!d->boxes.empty()) ++positives_[i];
    }));
  }
  return OkStatus();
}

std::optional<Eigen::Vector3d> RunRecorder::truth_at(TimeNs t) const {
  if (truth_.empty()) return std::nullopt;
  auto it = std::lower_bound(truth_.begin(), truth_.end(), t, [](const auto& s, TimeNs v) { return s.first < v; });
  if (it == truth_.end()) return truth_.back().second;
  if (it != truth_.begin() && (t - std::prev(it)->first) < (it->first - t)) --it;
  return it->second;
}

RunTrace RunRecorder::trace(int robot) const {
  RunTrace tr;
  for (const auto& [t, p] : truth_) tr.truth_time.push_back(seconds(t)), tr.truth.push_back(p);
  tr.robots = paths_;
  std::sort(tr.robots.begin(), tr.robots.end(), [](const RobotPath& a, const RobotPath& b) { return a.id < b.id; });
  if (robot >= 0 && robot < int(robots_.size())) tr.estimate_robot = robots_[robot];
  for (const auto& e : estimates_) {
    if (e.robot != robot) continue;
    tr.estimate_time.push_back(e.time);
    tr.estimate.push_back(e.position);
    tr.estimate_covariance.push_back(e.covariance);
  }
  return tr;
}

std::vector<std::string> robot_names(const Engine& engine) {
  std::map<std::uint32_t, std::string> by_id;
  for (const auto& n : engine.spec().nodes) {
    const auto slash = n.name.find('/');
    if (n.robot_id != 0 && slash != std::string::npos) by_id.emplace(n.robot_id, n.name.substr(0, slash));
  }
  std::vector<std::string> names;
  for (const auto& [id, name] : by_id) names.push_back(name);
  return names;
}

}  // namespace mcdt::eval
