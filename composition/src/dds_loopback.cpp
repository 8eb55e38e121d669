#include "engrais/composition/dds_loopback.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "engrais/composition/error.hpp"

namespace engrais::composition {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr const char* kLoopback = "127.0.0.1";

rtps::Locator_t loopback_locator() {
  rtps::Locator_t locator;  // port 0: Fast DDS fills in the domain's well-known ports
  rtps::IPLocator::setIPv4(locator, kLoopback);
  return locator;
}

bool is_loopback(const rtps::Locator_t& locator) {
  return locator.kind == LOCATOR_KIND_UDPv4 && rtps::IPLocator::isLocal(locator) &&
         !rtps::IPLocator::isMulticast(locator);
}

void check_list(const rtps::LocatorList_t& list, const std::string& what,
                std::vector<std::string>& out) {
  for (const auto& locator : list) {
    if (!is_loopback(locator)) out.push_back(what + " " + rtps::IPLocator::to_string(locator));
  }
}

}  // namespace

bool env_flag(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' && std::string(value) != "0";
}

void restrict_to_loopback(dds::DomainParticipantQos& qos) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {kLoopback};
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {udp};
  auto& wire = qos.wire_protocol();
  wire.builtin.metatrafficMulticastLocatorList.clear();
  wire.builtin.metatrafficUnicastLocatorList.clear();
  wire.builtin.metatrafficUnicastLocatorList.push_back(loopback_locator());
  wire.builtin.initialPeersList.clear();
  wire.builtin.initialPeersList.push_back(loopback_locator());
  wire.default_multicast_locator_list.clear();
  wire.default_unicast_locator_list.clear();
  wire.default_unicast_locator_list.push_back(loopback_locator());
}

void restrict_to_address(dds::DomainParticipantQos& qos, const std::string& ipv4) {
  rtps::Locator_t locator;
  if (!rtps::IPLocator::setIPv4(locator, ipv4) || !rtps::IPLocator::isIPv4(ipv4))
    throw GraphError(std::string(kInterfaceEnv) + "='" + ipv4 + "' is not an IPv4 address");
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  // Fast DDS sends to a peer on one of this machine's own addresses (a discovery server beside
  // the host) through 127.0.0.1, so loopback must stay allowed; nothing announces it.
  udp->interfaceWhiteList = {ipv4, kLoopback};
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {udp};
  auto& wire = qos.wire_protocol();
  wire.builtin.metatrafficMulticastLocatorList.clear();
  wire.builtin.metatrafficUnicastLocatorList.clear();
  wire.builtin.metatrafficUnicastLocatorList.push_back(locator);
  wire.builtin.initialPeersList.clear();
  wire.default_multicast_locator_list.clear();
  wire.default_unicast_locator_list.clear();
  wire.default_unicast_locator_list.push_back(locator);
}

std::vector<std::string> loopback_violations(const dds::DomainParticipantQos& qos) {
  std::vector<std::string> out;
  if (qos.transport().use_builtin_transports) out.push_back("the built-in transports are on");
  for (const auto& t : qos.transport().user_transports) {
    const auto* udp =
        dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get());
    if (udp == nullptr) {
      out.push_back("a transport other than UDPv4");
    } else if (udp->interfaceWhiteList != std::vector<std::string>{kLoopback}) {
      out.push_back("a UDPv4 transport not whitelisted to 127.0.0.1 alone");
    }
  }
  const auto& wire = qos.wire_protocol();
  if (wire.builtin.metatrafficUnicastLocatorList.empty())
    out.push_back("no metatraffic unicast locator (Fast DDS would pick every interface)");
  if (wire.default_unicast_locator_list.empty())
    out.push_back("no default unicast locator (Fast DDS would pick every interface)");
  check_list(wire.builtin.metatrafficMulticastLocatorList, "metatraffic multicast", out);
  check_list(wire.builtin.metatrafficUnicastLocatorList, "metatraffic unicast", out);
  check_list(wire.builtin.initialPeersList, "initial peer", out);
  check_list(wire.default_multicast_locator_list, "default multicast", out);
  check_list(wire.default_unicast_locator_list, "default unicast", out);
  for (const auto& server : wire.builtin.discovery_config.m_DiscoveryServers)
    check_list(server.metatrafficUnicastLocatorList, "discovery server", out);
  // Fast DDS reads this variable itself when it creates the participant.
  if (const char* servers = std::getenv("ROS_DISCOVERY_SERVER")) {
    std::string list(servers);
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t end = std::min(list.find(';', at), list.size());
      const std::string entry = list.substr(at, end - at);
      if (!entry.empty() && entry.rfind("127.", 0) != 0 && entry.rfind("localhost", 0) != 0)
        out.push_back("ROS_DISCOVERY_SERVER entry " + entry);
      at = end + 1;
    }
  }
  return out;
}

void check_loopback_requirement(const dds::DomainParticipantQos& qos, const std::string& who) {
  if (!env_flag(kRequireLoopbackEnv)) return;
  const auto violations = loopback_violations(qos);
  if (violations.empty()) return;
  std::string what;
  for (const auto& v : violations) what += (what.empty() ? "" : "; ") + v;
  throw GraphError("Fast DDS participant '" + who + "' is not restricted to loopback (" + what +
                   ") although " + kRequireLoopbackEnv + " is set; set " + kLoopbackEnv +
                   "=1 or the graph's loopback_only");
}

}  // namespace engrais::composition
