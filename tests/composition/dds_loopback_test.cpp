// The loopback restriction of Fast DDS participants, on the QoS alone (no participant is created).
#include "engrais/composition/dds_loopback.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "engrais/composition/error.hpp"

namespace engrais::composition {
namespace {

namespace dds = eprosima::fastdds::dds;

dds::DomainParticipantQos default_qos() {
  dds::DomainParticipantQos qos;
  dds::DomainParticipantFactory::get_instance()->get_default_participant_qos(qos);
  return qos;
}

TEST(DdsLoopback, DefaultQosReachesBeyondLoopbackAndTheRestrictionFixesIt) {
  ::unsetenv("ROS_DISCOVERY_SERVER");
  dds::DomainParticipantQos qos = default_qos();
  EXPECT_FALSE(loopback_violations(qos).empty());
  restrict_to_loopback(qos);
  const auto left = loopback_violations(qos);
  EXPECT_TRUE(left.empty()) << left.front();
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_FALSE(qos.wire_protocol().builtin.initialPeersList.empty());
}

// ENGRAIS_DDS_INTERFACE: one address announced, UDPv4 only (no shared memory across network
// namespaces), no multicast, no initial peer; loopback allowed for a peer on the same machine.
TEST(DdsInterface, RestrictsToOneAddressWithoutMulticastOrSharedMemory) {
  dds::DomainParticipantQos qos = default_qos();
  restrict_to_address(qos, "10.213.77.4");
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  const auto& wire = qos.wire_protocol();
  EXPECT_TRUE(wire.builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(wire.default_multicast_locator_list.empty());
  EXPECT_TRUE(wire.builtin.initialPeersList.empty());
  ASSERT_EQ(wire.default_unicast_locator_list.size(), 1u);
  EXPECT_EQ(
      eprosima::fastrtps::rtps::IPLocator::toIPv4string(*wire.default_unicast_locator_list.begin()),
      "10.213.77.4");
  EXPECT_THROW(restrict_to_address(qos, "central"), GraphError);
  EXPECT_THROW(restrict_to_address(qos, "10.1.2"), GraphError);
}

TEST(DdsLoopback, RequirementRefusesAnUnrestrictedQosNamingIt) {
  ::unsetenv("ROS_DISCOVERY_SERVER");
  ::setenv(kRequireLoopbackEnv, "1", 1);
  dds::DomainParticipantQos qos = default_qos();
  try {
    check_loopback_requirement(qos, "test/participant");
    ADD_FAILURE() << "no error";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.what()).find("'test/participant' is not restricted to loopback"),
              std::string::npos)
        << e.what();
  }
  restrict_to_loopback(qos);
  EXPECT_NO_THROW(check_loopback_requirement(qos, "test/participant"));
  // A discovery server elsewhere, named the way Fast DDS reads it itself, is not loopback.
  ::setenv("ROS_DISCOVERY_SERVER", "192.0.2.7:11811", 1);
  EXPECT_THROW(check_loopback_requirement(qos, "test/participant"), GraphError);
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
  EXPECT_NO_THROW(check_loopback_requirement(qos, "test/participant"));
  ::unsetenv("ROS_DISCOVERY_SERVER");
  ::unsetenv(kRequireLoopbackEnv);
}

}  // namespace
}  // namespace engrais::composition
