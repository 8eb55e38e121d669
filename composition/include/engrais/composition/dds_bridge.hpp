#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engrais/composition/bus.hpp"
#include "engrais/composition/graph.hpp"
#include "engrais/composition/logger.hpp"

namespace engrais::composition {

// A remote host's clock further than this from this host's (estimated from its samples' source
// stamps, clock_offset.hpp) is logged as a warning with the offset, and its messages' header
// stamps are moved into this host's clock. An NTP-kept LAN is within milliseconds; the
// selector's staleness limit (max_message_age) is 0.5 s.
inline constexpr Duration kClockOffsetBudget = std::chrono::milliseconds(50);

struct DdsSettings {
  int domain_id = 0;
  std::string participant_name;
  // "ip:port" of a Fast DDS discovery server (fast-discovery-server -i 0); empty: the standard
  // ROS_DISCOVERY_SERVER variable if set (Fast DDS reads it itself), else simple discovery.
  std::string discovery_server;
  // Simple discovery sent by unicast to these IPv4 addresses too (the graph's discovery_peers),
  // on top of ENGRAIS_DDS_INTERFACE, which alone announces to no one.
  std::vector<std::string> discovery_peers;
  // UDPv4 through 127.0.0.1 only, unicast discovery (see dds_loopback.hpp); also forced on by
  // ENGRAIS_DDS_LOOPBACK=1.
  bool loopback_only = false;
  // DDS-Security: a folder made by scripts/make-security.sh (ca.cert.pem, governance.p7s and,
  // for each host, HOST.cert.pem, HOST.key.pem, HOST.permissions.p7s) and the host whose
  // identity this participant takes. Empty: no security (the ENGRAIS_DDS_SECURITY variable,
  // read by Host, names the folder for one host whatever its graph says).
  std::string security_dir;
  std::string security_identity;
};

// The files of `dir` that a participant of host `identity` needs, in the order Fast DDS's
// properties take them; throws GraphError naming the first one missing.
struct SecurityFiles {
  std::string ca, governance, certificate, key, permissions;
};
SecurityFiles security_files(const std::string& dir, const std::string& identity);

// Carries the topics whose publishers and subscribers live in different processes over Fast DDS,
// with ROS 2 naming on the wire ("rt/front/scan", "sensor_msgs::msg::dds_::LaserScan_"). Local
// publications are written to DDS as they are published; samples from other participants are
// delivered to the local subscribers through the executor. Samples written by this participant
// itself are dropped, so a topic can have publishers on both sides.
class DdsBridge {
 public:
  DdsBridge(DdsSettings settings, std::shared_ptr<LogSink> log_sink, const Clock& clock);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  void export_topic(Topic& topic, const TopicQos& qos);  // local publishers -> DDS
  void import_topic(Topic& topic, const TopicQos& qos);  // DDS -> local subscribers

  std::size_t writer_count() const;
  std::size_t reader_count() const;
  // Number of remote endpoints matched so far (writers' subscriptions + readers' publications).
  std::size_t matched_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace engrais::composition
