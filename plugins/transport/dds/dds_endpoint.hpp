#pragma once
/// \file
/// A DDS participant with one topic, a writer and a reader in a team's partition: what a
/// bridge node needs. RAII over the Cyclone DDS C API; no SDK message knowledge.
///
/// \code
///   EndpointOptions o;  o.domain_id = 7;  o.team = "red";  o.topic = "mcdt_pose";
///   auto ep = Endpoint::open(&mcdt_wire_PoseSample_desc, o);
///   (*ep)->write(&sample);
///   (*ep)->take(64, [](const void* sample) { ... });
/// \endcode

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <dds/dds.h>

#include <mcdt/status.hpp>

namespace mcdt::transport::dds {

/// How a participant finds its peers.
enum class Network {
  kLoopback,  ///< 127.0.0.1 on `lo` only, unicast discovery, no multicast (tests, one host)
  kSystem,    ///< Cyclone's own configuration: $CYCLONEDDS_URI, else its defaults
};

struct EndpointOptions {
  std::uint32_t domain_id = 0;
  Network network = Network::kLoopback;
  int max_participants = 32;  ///< loopback: participant indices probed by discovery
  std::string team = "mcdt";  ///< the DDS partition: teams on one domain do not see each other
  std::string topic;
  bool reliable = false;      ///< false: best effort
  int history_depth = 8;      ///< KEEP_LAST per sending robot (the topic's key)
  /// DDS Security: a directory made by scripts/make_dds_security.sh (empty: no security).
  /// The participant authenticates as robot `security_robot_id`.
  std::string security_dir;
  std::uint32_t security_robot_id = 0;
};

/// The <CycloneDDS> configuration of a loopback-only domain.
std::string loopback_config(int max_participants);

/// The DDS Security properties (name, value) of a participant authenticating as
/// `robot_id` with the files in `dir`: plugin libraries, identity CA, certificate and
/// key, permissions CA, signed governance and permissions. Checks that the files exist.
Result<std::vector<std::pair<std::string, std::string>>> security_properties(const std::string& dir,
                                                                               std::uint32_t robot_id);

class Endpoint {
 public:
  static Result<std::unique_ptr<Endpoint>> open(const dds_topic_descriptor_t* type, const EndpointOptions& options);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  Status write(const void* sample);
  /// Takes up to `max` samples, calling `on_sample` for each one with valid data.
  /// Returns how many were taken (invalid ones included) or an error.
  Result<int> take(int max, const std::function<void(const void*)>& on_sample);
  /// Remote writers matched with our reader (a peer has been discovered).
  int matched_writers() const;

 private:
  Endpoint() = default;
  dds_entity_t participant_ = 0, reader_ = 0, writer_ = 0;
  std::uint32_t domain_id_ = 0;
};

}  // namespace mcdt::transport::dds
