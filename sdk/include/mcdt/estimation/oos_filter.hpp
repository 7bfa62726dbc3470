#pragma once
/// \file
/// Out-of-sequence measurement handling: a bounded, time-ordered cache of measurements
/// and the filter state after each, so a late measurement is inserted where it belongs
/// and the filter re-runs predict/update from that point (METHOD.md Steps 4-7).
///
/// - In-order measurement: predict to its time, update, append.
/// - Late measurement (older than the newest, not older than the oldest cached): insert
///   in time order (after those of equal time), restart from the state just before it,
///   re-run all later ones. The result equals in-order delivery to round-off.
/// - Older than everything cached (the cache has moved on): dropped, counted.
/// - The cache keeps `capacity` entries; the oldest falls out and its posterior becomes
///   the base state that re-filtering starts from.
///
/// Every measurement is one EKF update (H = [I 0], or the box's iterated EKF with
/// box_updates) with the decelerating model between them, optionally chi-square gated (rejected ones stay cached, marked, and are
/// re-gated when re-filtered). Reset policies (gaps, clock jumps) belong to the caller:
/// call reset().
///
/// \code
///   OutOfSequenceFilter f(model, model.initial_state(z0, t0));
///   auto r = f.insert({t, z, R, robot_id});
///   if (!r) return r.status();
///   const PersonState& now = f.latest();
/// \endcode

#include <cstddef>
#include <deque>
#include <optional>

#include <Eigen/Core>

#include "mcdt/estimation/chi_square.hpp"
#include "mcdt/estimation/decelerating_model.hpp"
#include "mcdt/estimation/gaussian_state.hpp"
#include "mcdt/geometry/box_observation.hpp"
#include "mcdt/status.hpp"

namespace mcdt::estimation {

/// A world position measurement of the person (the output of geometry::box_to_world),
/// optionally with the box it came from for an image-space update.
struct PositionMeasurement {
  double time = 0;  ///< capture time, s
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  int source = 0;  ///< robot id, for bookkeeping
  /// The box behind z. With OosFilterOptions::box_updates the filter updates with it
  /// (estimation/box_update.hpp) instead of z, R.
  std::optional<geometry::BoxObservation> box;
};

struct OosFilterOptions {
  std::size_t capacity = 30;  ///< reference: 20-40 entries
  /// Gate probability for chi-square(3) on the NIS; unset = no gating.
  std::optional<double> gate_probability;
  /// Update with a measurement's box (image space, iterated EKF) where it has one; z, R
  /// where it has none or the box cannot be predicted from the state (counted).
  bool box_updates = false;
};

enum class InsertOutcome {
  kAppended,       ///< newest so far: processed directly
  kReordered,      ///< late: inserted and the later ones re-filtered
  kDroppedTooOld,  ///< older than the cache: ignored (counted)
};

class OutOfSequenceFilter {
 public:
  /// Options are checked by create(); the constructor clamps capacity to >= 1.
  OutOfSequenceFilter(ExponentialDecelerationModel model, PersonState initial,
                      OosFilterOptions options = {});
  static Result<OutOfSequenceFilter> create(ExponentialDecelerationModel model,
                                            PersonState initial, OosFilterOptions options = {});

  /// Inserts one measurement. InvalidArgument on NaN/inf or a non-PSD R (nothing changes).
  Result<InsertOutcome> insert(const PositionMeasurement& m);

  /// Posterior after the newest measurement (the initial state before any).
  const PersonState& latest() const;
  /// latest() predicted to time t >= latest().time.
  Result<PersonState> predicted(double t) const;

  /// Forgets everything and starts again from `initial`. Counters are kept.
  void reset(const PersonState& initial);

  std::size_t size() const { return entries_.size(); }
  std::size_t dropped_too_old() const { return dropped_; }
  std::size_t reordered() const { return reordered_; }
  /// Measurements currently rejected by the gate, plus those evicted while rejected.
  std::size_t gated_out() const;
  /// Image-space updates done, and boxes that fell back to z, R (not predictable from the
  /// state, e.g. behind the camera), counting re-filtered ones again.
  std::size_t box_updates() const { return box_updates_; }
  std::size_t box_fallbacks() const { return box_fallbacks_; }

 private:
  struct Entry {
    PositionMeasurement m;
    PersonState posterior;
    bool accepted = true;
  };
  Status process(const PersonState& prior, Entry& e) const;

  ExponentialDecelerationModel model_;
  OosFilterOptions options_;
  std::optional<ChiSquareGate> gate_;
  PersonState base_;
  std::deque<Entry> entries_;
  std::size_t dropped_ = 0, reordered_ = 0, evicted_rejected_ = 0;
  mutable std::size_t box_updates_ = 0, box_fallbacks_ = 0;
};

}  // namespace mcdt::estimation
