#pragma once
/// \file
/// Track: the fused estimate of the person, position and velocity with covariance, and
/// where the track stands in its life (search, tentative, confirmed).

#include <cstdint>

#include <Eigen/Core>

#include "mcdt/message_type.hpp"
#include "mcdt/stamp.hpp"

namespace mcdt {

/// A track's life (estimation/track_lifecycle.hpp): no track (search), a track that may
/// be a false positive (tentative: it may steer the ROI, nothing else), a confirmed one.
enum class TrackStatus : std::uint8_t { kSearch, kTentative, kConfirmed };

const char* to_string(TrackStatus status);

struct Track {
  /// The track is confirmed: only then may a consumer act on it (bias correction,
  /// control, scoring). Always equal to status == kConfirmed.
  bool initialized = false;
  TrackStatus status = TrackStatus::kSearch;
  /// state/covariance hold an estimate: the track's (tentative, confirmed) or, in search
  /// after a confirmed track was lost, its last estimate (where to look first).
  bool has_estimate = false;
  std::uint64_t track_id = 0;  ///< 1, 2, ... per track started by the producer; 0: none yet
  TimeNs time = 0;  ///< the time the state refers to
  Eigen::Matrix<double, 6, 1> state = Eigen::Matrix<double, 6, 1>::Zero();      ///< [p; v], world ENU
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  TimeNs last_update = 0;  ///< capture time of the last fused measurement
};

inline const char* to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::kSearch: return "search";
    case TrackStatus::kTentative: return "tentative";
    case TrackStatus::kConfirmed: return "confirmed";
  }
  return "unknown";
}

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::Track, "mcdt.Track", 1);
