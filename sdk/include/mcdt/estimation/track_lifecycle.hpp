#pragma once
/// \file
/// A track's life, in small parts (initiator / confirmer / deleter, as in Stone Soup):
///
///   search --(an informative detection starts a track: TrackInitiator)--> tentative
///   tentative --(M of N frames hit, feet on the ground, agrees with a teammate)--> confirmed
///   tentative --(N frames without that)--> search        (a ghost that does not repeat)
///   confirmed --(no gated update for T s)--> search      (lost; the last estimate seeds it)
///
/// A "frame" is one detector run that looked for this person: each of the robot's own
/// runs, and a teammate's run that gave a gated measurement (a teammate's empty run says
/// nothing: it may have looked elsewhere). A "hit" is a frame whose measurement passed
/// the tracker's gate and agrees with the track's earlier detections
/// (DetectionAgreement), or started the track.
///
/// \code
///   TrackLifecycle life(options);
///   life.start(t);                                  // a detection started a track
///   life.frame(hit);                                // after every counted frame
///   if (life.status() == TrackStatus::kTentative && life.ready())
///     life.confirm(ground.consistent(z, var_z) && agrees(teammate));   // or delete
///   if (life.lost(t, last_hit_time)) ...           // search again
/// \endcode

#include <cstddef>
#include <deque>
#include <optional>

#include <Eigen/Core>

#include "mcdt/messages/track.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

/// Initiator: a measurement may start a track only when its position is known to
/// `max_sd` along every axis (the largest eigenvalue of R at most max_sd^2). A box the
/// ROI cut at top or bottom has no usable height, so its depth is unknown by hundreds of
/// metres: a track started there points the ROI anywhere along the ray.
struct TrackInitiator {
  double max_sd = 10.0;  ///< m

  bool may_start(const Eigen::Matrix3d& R) const;
};

/// Confirmer: M hits among the first N frames of a track.
class MofNConfirmer {
 public:
  /// Fails unless 1 <= m <= n.
  static Result<MofNConfirmer> create(std::size_t m, std::size_t n);

  void reset() { frames_ = hits_ = 0; }
  void record(bool hit);
  std::size_t frames() const { return frames_; }
  std::size_t hits() const { return hits_; }
  /// M hits reached within the first N frames.
  bool satisfied() const { return hits_ >= m_; }
  /// N frames seen, or too few left to reach M: the track cannot be confirmed.
  bool failed() const { return !satisfied() && (frames_ >= n_ || hits_ + (n_ - frames_) < m_); }
  /// All N frames seen.
  bool exhausted() const { return frames_ >= n_; }

 private:
  MofNConfirmer(std::size_t m, std::size_t n) : m_(m), n_(n) {}
  std::size_t m_ = 1, n_ = 1, frames_ = 0, hits_ = 0;
};

/// The estimate's feet are near the ground plane: the centroid height z (variance var_z)
/// against ground_z + h / 2, where h is the person prior and the ground plane itself is
/// known to ground_variance (the self-pose altitude error) -- a one-dof chi-square gate --
/// and var_z itself at most max_variance.
struct GroundConsistency {
  double ground_z = 0.0;
  double person_height_mean = 1.69, person_height_stddev = 0.10;
  double ground_variance = 1.0;      ///< m^2
  double gate_probability = 0.99;
  /// The estimate's own height variance must be below this to judge it, m^2: a track
  /// made of boxes whose height the ROI cut (metres of depth variance) is on no plane.
  double max_variance = 4.0;

  Status validate() const;
  bool consistent(double z, double var_z) const;
  /// The normalised squared distance the gate compares with its threshold.
  double nis(double z, double var_z) const;
};

/// Two tracks of the same person agree: chi-square(3) gate on their position
/// difference with both covariances plus `extra_variance` per axis (the robots' frames
/// differ by their residual self-pose errors).
struct TrackAgreement {
  double gate_probability = 0.999;
  double extra_variance = 0.5;  ///< m^2 per axis

  bool agree(const Eigen::Vector3d& a, const Eigen::Matrix3d& Pa, const Eigen::Vector3d& b,
             const Eigen::Matrix3d& Pb) const;
};

/// The confirmer's gate: do a tentative track's detections agree with one another? The
/// tracker's own gate cannot say: a new track starts humble (metres of prior variance),
/// so any second detection passes it. Here the detections so far make a position-only
/// estimate (information-weighted mean, covariance C); the next one agrees when
/// (z - m)^T (C + R + (max_speed dt)^2 I)^-1 (z - m) is inside the chi-square(3) gate,
/// the person having walked up to max_speed since the newest agreeing detection.
class DetectionAgreement {
 public:
  double gate_probability = 0.99;
  double max_speed = 2.0;  ///< m/s: brisk walking (1.4 m/s typical)

  void start(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t);
  bool agrees(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t) const;
  /// Adds an agreeing detection to the estimate.
  void add(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double t);

 private:
  Eigen::Matrix3d walked(double t) const;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
  double time_ = 0;
};

struct TrackLifecycleOptions {
  std::size_t confirm_hits = 3;     ///< M
  std::size_t confirm_frames = 5;   ///< N
  double lost_after_s = 2.0;        ///< T
};

/// The state machine, with the confirmer and the deleter; the checks that need the
/// estimate (GroundConsistency, TrackAgreement) are the caller's, passed to confirm().
class TrackLifecycle {
 public:
  static Result<TrackLifecycle> create(const TrackLifecycleOptions& options);

  TrackStatus status() const { return status_; }
  std::uint64_t track_id() const { return track_id_; }
  /// A detection started a new track (counted as its first frame and hit).
  void start();
  /// A counted frame of the current track.
  void frame(bool hit);
  /// Tentative and M of N reached: the caller checks the estimate and calls confirm().
  bool ready() const { return status_ == TrackStatus::kTentative && confirmer_.satisfied(); }
  /// Tentative, and M of N can no longer be reached or the N frames ran out: remove().
  bool failed() const {
    return status_ == TrackStatus::kTentative && (confirmer_.failed() || confirmer_.exhausted());
  }
  /// From ready(): confirmed when `checks_pass`, else the track stays tentative until
  /// its N frames run out.
  void confirm(bool checks_pass);
  /// Confirmed and the last hit is older than T: the caller deletes the track.
  bool lost(double now, double last_hit) const {
    return status_ == TrackStatus::kConfirmed && now - last_hit > options_.lost_after_s;
  }
  /// Back to search (a failed tentative track or a lost confirmed one).
  void remove();

  const TrackLifecycleOptions& options() const { return options_; }

 private:
  TrackLifecycle(const TrackLifecycleOptions& o, MofNConfirmer c) : options_(o), confirmer_(c) {}
  TrackLifecycleOptions options_;
  MofNConfirmer confirmer_;
  TrackStatus status_ = TrackStatus::kSearch;
  std::uint64_t track_id_ = 0;
};

}  // namespace mcdt::estimation
