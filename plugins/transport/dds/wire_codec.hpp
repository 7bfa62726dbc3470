#pragma once
/// \file
/// Conversions between the SDK's messages and the DDS wire types of mcdt_wire.idl.
///
/// Decoding is where bytes from outside enter the process, so the decoders are pure
/// functions with one job each: check a received sample completely (version, sender,
/// size, every number finite, covariances symmetric PSD, a consistent stamp) and either
/// convert it or say why not. Nothing here touches DDS entities.
///
/// \code
///   WireLimits limits{"red", 1, {2, 3}, 32};   // team, own id, teammates, max measurements
///   limits.max_time_difference_ns = 60 * kNsPerSecond;  limits.now_unix_ns = unix_now_ns();
///   auto decoded = decode_measurements(sample, limits);
///   if (!decoded) counters.reject(decoded.error().reason);   // never passed on
/// \endcode

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <mcdt/messages/pose.hpp>
#include <mcdt/messages/world_measurement.hpp>
#include <mcdt/stamp.hpp>

#include "mcdt_wire.h"

namespace mcdt::transport::dds {

/// Why a received sample was dropped (each is counted separately).
enum class RejectReason { kMalformed, kWrongVersion, kUnknownRobot, kOversized, kOtherTeam, kCount };
const char* to_string(RejectReason r);

struct Rejection {
  RejectReason reason;
  std::string detail;  ///< "measurement 2: covariance not symmetric"
};

/// What a receiver accepts.
struct WireLimits {
  std::string team;                          ///< samples of another team are refused
  std::uint32_t own_robot_id = 0;            ///< samples claiming this id are refused
  std::vector<std::uint32_t> known_robot_ids;  ///< teammates; empty: any other nonzero id
  std::uint32_t max_measurements = 32;       ///< per sample
  /// When > 0: capture and publish times further than this from `now_unix_ns` (the
  /// receiver's clock) are malformed: a stamp from the far past or future would corrupt
  /// a tracker's time order, and a clock that far off is a configuration error.
  std::int64_t max_time_difference_ns = 0;
  std::int64_t now_unix_ns = 0;
};

/// A decoded sample: the message, its stamp (capture time still in UNIX ns) and when the
/// sender published it (UNIX ns).
template <class Message>
struct Decoded {
  Message message;
  Stamp stamp;
  std::int64_t publish_time_unix_ns = 0;
};

template <class T>
using DecodeResult = std::variant<Decoded<T>, Rejection>;

DecodeResult<WorldMeasurements> decode_measurements(const mcdt_wire_WorldMeasurements& sample,
                                                    const WireLimits& limits);
DecodeResult<PoseWithCovariance> decode_pose(const mcdt_wire_PoseSample& sample, const WireLimits& limits);

/// A wire sample with the storage its sequences point into: keep it alive, and do not
/// copy it, while the sample is written. `stamp.capture_time` must already be UNIX ns.
struct EncodedMeasurements {
  mcdt_wire_WorldMeasurements sample{};
  std::string team;
  std::vector<mcdt_wire_WorldMeasurement> items;
  std::vector<mcdt_wire_BoxObservation> boxes;
  std::vector<std::vector<double>> mount_covariances;
  std::vector<mcdt_wire_Pose6> linearization_poses;
};
std::unique_ptr<EncodedMeasurements> encode_measurements(const WorldMeasurements& m, const Stamp& stamp,
                                                         std::int64_t publish_time_unix_ns, const std::string& team);
/// The sample points at `team`: keep it alive while the sample is written.
mcdt_wire_PoseSample encode_pose(const PoseWithCovariance& p, const Stamp& stamp, std::int64_t publish_time_unix_ns,
                                 const std::string& team);

}  // namespace mcdt::transport::dds
