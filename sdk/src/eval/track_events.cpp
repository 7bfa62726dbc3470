#include "mcdt/eval/track_events.hpp"

#include <algorithm>

namespace {

/// The median of the errors is above the distance (a track without samples is not).
bool is_false(std::vector<double> errors, double distance) {
  if (errors.empty()) return false;
  auto mid = errors.begin() + std::ptrdiff_t(errors.size() / 2);
  std::nth_element(errors.begin(), mid, errors.end());
  return *mid > distance;
}

}  // namespace

namespace mcdt::eval {

void TrackEventCounter::add(const Track& track, const std::optional<Eigen::Vector3d>& truth) {
  const double t = seconds(track.time);
  // A tracker without a life cycle only says `initialized`.
  const bool confirmed = track.status == TrackStatus::kConfirmed || track.initialized;
  if (have_previous_) {
    const double dt = std::max(0.0, t - previous_time_);
    if (previous_status_ == TrackStatus::kSearch) events_.search_s += dt;
    if (previous_status_ == TrackStatus::kTentative) events_.tentative_s += dt;
    const bool was_confirmed = previous_status_ == TrackStatus::kConfirmed;
    if (was_confirmed && !(confirmed && track.track_id == previous_id_)) {
      ++events_.deletions;
      events_.false_tracks += is_false(life_errors_, options_.false_track_distance) ? 1 : 0;
      life_errors_.clear();
    }
  }
  if (confirmed && (!any_confirmed_ || track.track_id != confirmed_id_)) {
    any_confirmed_ = true;
    confirmed_id_ = track.track_id;
    ++events_.confirmations;
    if (!events_.first_confirmed_s) events_.first_confirmed_s = t;
  }
  if (confirmed && truth) life_errors_.push_back((track.state.head<3>() - *truth).norm());
  if (confirmed && options_.reacquire_after_s && !events_.reacquired_s &&
      seconds(track.last_update) >= *options_.reacquire_after_s) {
    events_.reacquired_s = seconds(track.last_update) - *options_.reacquire_after_s;
  }
  have_previous_ = true;
  previous_time_ = std::max(previous_time_, t);
  previous_status_ = confirmed ? TrackStatus::kConfirmed : track.status;
  previous_id_ = track.track_id;
}

TrackEvents TrackEventCounter::events() const {
  TrackEvents e = events_;
  e.false_tracks += is_false(life_errors_, options_.false_track_distance) ? 1 : 0;
  return e;
}

}  // namespace mcdt::eval
