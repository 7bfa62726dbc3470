#include "dds_endpoint.hpp"

#include <filesystem>
#include <map>

#include <dds/security/dds_security_api_defs.h>
#include <mutex>

namespace mcdt::transport::dds {

namespace {

Status dds_error(const std::string& what, dds_return_t rc) {
  return Internal("DDS " + what + " failed: " + dds_strretcode(rc));
}

/// A domain is configured once per process (dds_create_domain); every endpoint on it
/// holds a reference, the last one deletes it.
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry r;
    return r;
  }
  Status acquire(std::uint32_t id, const EndpointOptions& o) {
    std::lock_guard<std::mutex> lk(m_);
    auto& d = domains_[id];
    if (d.refs++ > 0) return OkStatus();
    if (o.network == Network::kSystem) return OkStatus();  // Cyclone reads $CYCLONEDDS_URI itself
    const std::string xml = loopback_config(o.max_participants);
    const dds_entity_t h = dds_create_domain(id, xml.c_str());
    if (h < 0) {
      --d.refs;
      return dds_error("dds_create_domain(" + std::to_string(id) + ")", h);
    }
    d.handle = h;
    return OkStatus();
  }
  void release(std::uint32_t id) {
    std::lock_guard<std::mutex> lk(m_);
    auto it = domains_.find(id);
    if (it == domains_.end() || --it->second.refs > 0) return;
    if (it->second.handle > 0) dds_delete(it->second.handle);
    domains_.erase(it);
  }

 private:
  struct Domain {
    dds_entity_t handle = 0;
    int refs = 0;
  };
  std::mutex m_;
  std::map<std::uint32_t, Domain> domains_;
};

}  // namespace

std::string loopback_config(int max_participants) {
  // Unicast discovery to the participant indices 0..max on 127.0.0.1 (SPDP over
  // multicast is off, and `lo` has no multicast anyway): nothing leaves the host.
  return "<CycloneDDS><Domain id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(max_participants) +
         "</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "</Domain></CycloneDDS>";
}

Result<std::vector<std::pair<std::string, std::string>>> security_properties(const std::string& dir,
                                                                               std::uint32_t robot_id) {
  const std::string id = std::to_string(robot_id);
  const std::string files[] = {"ca_cert.pem", "robot" + id + "_cert.pem", "robot" + id + "_key.pem",
                               "governance.p7s", "permissions.p7s"};
  for (const auto& f : files) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(dir + "/" + f, ec))
      return NotFound("DDS Security: " + dir + "/" + f + " is missing (make it with scripts/make_dds_security.sh " +
                      dir + " " + id + " ...)");
  }
  const std::string lib = MCDT_DDS_SECURITY_LIB_DIR;
  auto file = [&](const std::string& f) { return "file:" + std::filesystem::absolute(dir + "/" + f).string(); };
  return std::vector<std::pair<std::string, std::string>>{
      {DDS_SEC_PROP_AUTH_LIBRARY_PATH, lib + "/libdds_security_auth.so"},
      {DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication"},
      {DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, lib + "/libdds_security_crypto.so"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_PATH, lib + "/libdds_security_ac.so"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control"},
      {DDS_SEC_PROP_AUTH_IDENTITY_CA, file(files[0])},
      {DDS_SEC_PROP_AUTH_IDENTITY_CERT, file(files[1])},
      {DDS_SEC_PROP_AUTH_PRIV_KEY, file(files[2])},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, file(files[0])},
      {DDS_SEC_PROP_ACCESS_GOVERNANCE, file(files[3])},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS, file(files[4])},
  };
}

Result<std::unique_ptr<Endpoint>> Endpoint::open(const dds_topic_descriptor_t* type, const EndpointOptions& o) {
  if (o.topic.empty()) return InvalidArgument("DDS topic name is empty");
  if (o.team.empty()) return InvalidArgument("team (DDS partition) is empty");
  MCDT_RETURN_IF_ERROR(DomainRegistry::instance().acquire(o.domain_id, o));
  std::unique_ptr<Endpoint> ep(new Endpoint());
  ep->domain_id_ = o.domain_id;
  dds_qos_t* pqos = dds_create_qos();
  if (!o.security_dir.empty()) {
    auto props = security_properties(o.security_dir, o.security_robot_id);
    if (!props) {
      dds_delete_qos(pqos);
      return props.status();
    }
    for (const auto& [name, value] : *props) dds_qset_prop(pqos, name.c_str(), value.c_str());
  }
  ep->participant_ = dds_create_participant(o.domain_id, pqos, nullptr);
  dds_delete_qos(pqos);
  if (ep->participant_ < 0) {
    const dds_return_t rc = ep->participant_;
    ep->participant_ = 0;  // the destructor still releases the domain
    return dds_error("dds_create_participant(domain " + std::to_string(o.domain_id) + ")", rc);
  }
  dds_qos_t* qos = dds_create_qos();
  if (o.reliable)
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  else
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, o.history_depth);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  dds_qos_t* part = dds_create_qos();
  dds_qset_partition1(part, o.team.c_str());
  const dds_entity_t topic = dds_create_topic(ep->participant_, type, o.topic.c_str(), nullptr, nullptr);
  const dds_entity_t pub = topic < 0 ? topic : dds_create_publisher(ep->participant_, part, nullptr);
  const dds_entity_t sub = pub < 0 ? pub : dds_create_subscriber(ep->participant_, part, nullptr);
  ep->writer_ = sub < 0 ? sub : dds_create_writer(pub, topic, qos, nullptr);
  ep->reader_ = ep->writer_ < 0 ? ep->writer_ : dds_create_reader(sub, topic, qos, nullptr);
  dds_delete_qos(qos);
  dds_delete_qos(part);
  if (ep->reader_ < 0) return dds_error("creating topic '" + o.topic + "', writer and reader", ep->reader_);
  return ep;
}

Endpoint::~Endpoint() {
  if (participant_ > 0) dds_delete(participant_);  // deletes its topic, writer and reader
  DomainRegistry::instance().release(domain_id_);
}

Status Endpoint::write(const void* sample) {
  const dds_return_t rc = dds_write(writer_, sample);
  return rc < 0 ? dds_error("dds_write", rc) : OkStatus();
}

Result<int> Endpoint::take(int max, const std::function<void(const void*)>& on_sample) {
  constexpr int kBatch = 32;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  int total = 0;
  while (total < max) {
    for (auto& s : samples) s = nullptr;  // null: Cyclone loans its own buffers
    const dds_return_t n = dds_take(reader_, samples, infos, kBatch, kBatch);
    if (n < 0) return dds_error("dds_take", n);
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) on_sample(samples[i]);
    if (n > 0) (void)dds_return_loan(reader_, samples, n);
    total += n;
    if (n < kBatch) break;
  }
  return total;
}

int Endpoint::matched_writers() const {
  const dds_return_t n = dds_get_matched_publications(reader_, nullptr, 0);
  return n < 0 ? 0 : static_cast<int>(n);
}

}  // namespace mcdt::transport::dds
