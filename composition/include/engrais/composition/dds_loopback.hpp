// Keeping Fast DDS participants on this machine. Default discovery multicasts on every interface,
// the LAN included; tests and benchmarks must not, so they ask for loopback only: UDPv4 through
// 127.0.0.1 alone, no multicast, discovery by unicast to 127.0.0.1 (or through a discovery
// server that the caller names, which must then listen on loopback too).
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

namespace engrais::composition {

// Set to 1, every participant the DDS bridge creates is restricted to loopback, whatever the
// graph says (tests and benchmarks set it for the engrais-host processes they start).
inline constexpr const char* kLoopbackEnv = "ENGRAIS_DDS_LOOPBACK";
// Set to 1, creating a participant that is not restricted to loopback is an error (the test
// suite sets it, so that a test that forgets the restriction fails instead of reaching the LAN).
inline constexpr const char* kRequireLoopbackEnv = "ENGRAIS_DDS_REQUIRE_LOOPBACK";

// Set to an IPv4 address of this machine, every participant is restricted to it: UDPv4 through
// that interface (and loopback, for peers on this machine), no multicast, no shared memory (which
// would cross network namespaces), so discovery needs a discovery server. For a board on several
// networks, and for the tests that run each host in a network namespace of its own.
// ENGRAIS_DDS_LOOPBACK wins when both are set.
inline constexpr const char* kInterfaceEnv = "ENGRAIS_DDS_INTERFACE";

// Whether `name` is set to a value other than empty or "0".
bool env_flag(const char* name);

// Replaces the participant's transports and locators by UDPv4 on 127.0.0.1 with unicast
// discovery (initial peer 127.0.0.1). Discovery-server settings already in `qos` are kept.
void restrict_to_loopback(eprosima::fastdds::dds::DomainParticipantQos& qos);

// Replaces the participant's transports and locators by UDPv4 on `ipv4` (announced) and
// 127.0.0.1 (for peers on this machine), without multicast and without initial peers. Throws
// GraphError when `ipv4` is not an IPv4 address.
void restrict_to_address(eprosima::fastdds::dds::DomainParticipantQos& qos,
                         const std::string& ipv4);

// What in `qos` could reach beyond loopback (empty: nothing).
std::vector<std::string> loopback_violations(
    const eprosima::fastdds::dds::DomainParticipantQos& qos);

// Throws GraphError naming `who` and the violations when kRequireLoopbackEnv is set and
// `qos` is not restricted to loopback.
void check_loopback_requirement(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                                const std::string& who);

}  // namespace engrais::composition
