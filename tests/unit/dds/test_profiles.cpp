// deploy/dds/rotamag_profiles.xml: every profile loads and carries the QoS docs/dds.md promises (read back from
// Fast DDS's own parser, so a misspelt element or a value Fast DDS ignores shows up here).
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"

namespace rotamag::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class ProfilesTest : public testing::DdsTest {
 protected:
  void SetUp() override {
    testing::DdsTest::SetUp();
    ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(profilesFile()),
              ReturnCode_t::RETCODE_OK)
        << profilesFile();
  }
  static fdds::DomainParticipantQos participant(const std::string& name) {
    fdds::DomainParticipantQos q;
    EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(name, q),
              ReturnCode_t::RETCODE_OK)
        << name;
    return q;
  }
  template <class D>
  static std::shared_ptr<D> transport(const fdds::DomainParticipantQos& q) {
    for (const auto& t : q.transport().user_transports) {
      if (auto d = std::dynamic_pointer_cast<D>(t)) return d;
    }
    return nullptr;
  }
};

TEST_F(ProfilesTest, DefaultFileIsTheShippedOne) {
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  EXPECT_EQ(profilesFile(), std::string(ROTAMAG_SOURCE_DIR) + "/deploy/dds/rotamag_profiles.xml");
  EXPECT_EQ(participantProfile(), "rotamag.participant");
  ::setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", "rotamag.participant.lab", 1);
  EXPECT_EQ(participantProfile(), "rotamag.participant.lab");
}

// The opt-in shm_only profile: shared memory only, discovery included: no UDP transport, no locator lists (the SHM
// transport's own discovery and user ports), so no socket and no packet (LocalityTest.ShmOnlyParticipantsOpenNoSocket).
TEST_F(ProfilesTest, ShmOnlyParticipantIsSharedMemoryOnly) {
  const auto q = participant("rotamag.participant.shm_only");
  EXPECT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(q.transport().user_transports.size(), 1u);
  auto shm = transport<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(q);
  ASSERT_NE(shm, nullptr);
  EXPECT_GE(shm->segment_size(), 4u * 1024u * 1024u);  // several 1.2 MB frames
  EXPECT_EQ(transport<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(q), nullptr);
  const auto& b = q.wire_protocol().builtin;
  EXPECT_EQ(b.discovery_config.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(b.metatrafficUnicastLocatorList.empty());
  EXPECT_TRUE(b.initialPeersList.empty());
  EXPECT_TRUE(q.wire_protocol().default_unicast_locator_list.empty());
  EXPECT_TRUE(q.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 3);
  EXPECT_EQ(b.discovery_config.leaseDuration_announcementperiod.seconds, 1);
}

TEST_F(ProfilesTest, DefaultParticipantStaysOnLoopback) {
  const auto q = participant("rotamag.participant");
  EXPECT_FALSE(q.transport().use_builtin_transports);
  auto shm = transport<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(q);
  ASSERT_NE(shm, nullptr);
  EXPECT_GE(shm->segment_size(), 4u * 1024u * 1024u);  // several 1.2 MB frames
  auto udp = transport<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(q);
  ASSERT_NE(udp, nullptr);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);
  EXPECT_EQ(udp->interfaceWhiteList[0], "127.0.0.1");
  EXPECT_GE(udp->sendBufferSize, 4u * 1024u * 1024u);
  EXPECT_GE(udp->receiveBufferSize, 4u * 1024u * 1024u);
  EXPECT_GE(udp->maxInitialPeersRange, 12u);  // a whole bench per domain finds itself

  const auto& b = q.wire_protocol().builtin;
  EXPECT_EQ(b.discovery_config.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(b.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(b.metatrafficUnicastLocatorList.size(), 1u);
  for (const auto& l : b.metatrafficUnicastLocatorList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
  }
  ASSERT_EQ(b.initialPeersList.size(), 1u);
  for (const auto& l : b.initialPeersList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
  }
  EXPECT_TRUE(q.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_EQ(b.discovery_config.leaseDuration.seconds, 3);
  EXPECT_EQ(b.discovery_config.leaseDuration_announcementperiod.seconds, 1);
}

TEST_F(ProfilesTest, LabAndDiscoveryClientProfilesLoad) {
  // Loaded and inspected only: a participant is never created from them here (they leave this host).
  const auto lab = participant("rotamag.participant.lab");
  EXPECT_FALSE(lab.transport().use_builtin_transports);
  ASSERT_EQ(lab.wire_protocol().builtin.metatrafficMulticastLocatorList.size(), 1u);
  for (const auto& l : lab.wire_protocol().builtin.metatrafficMulticastLocatorList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "239.255.0.1");
  }
  auto udp = transport<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(lab);
  ASSERT_NE(udp, nullptr);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);  // one named interface, never all of them
  EXPECT_EQ(udp->TTL, 1);

  const auto client = participant("rotamag.participant.discovery_client");
  const auto& dc = client.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(dc.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(dc.m_DiscoveryServers.size(), 1u);
  const auto& server = dc.m_DiscoveryServers.front();
  ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
  for (const auto& l : server.metatrafficUnicastLocatorList) EXPECT_EQ(l.port, 11811u);
}

struct RoleQos {
  const char* role;
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  int32_t writer_depth;
  int32_t reader_depth;
  fdds::DataSharingKind data_sharing;
};

class RoleProfilesTest : public ProfilesTest, public ::testing::WithParamInterface<RoleQos> {};

TEST_P(RoleProfilesTest, BothSidesSetExplicitly) {
  const RoleQos r = GetParam();
  // Fast DDS 2.9 reads endpoint profiles through a Publisher / Subscriber (a loopback participant).
  Node node(testing::uniqueService("profiles"));
  fdds::Publisher* pub = node.participant()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = node.participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  ASSERT_NE(sub, nullptr);
  fdds::DataWriterQos w;
  fdds::DataReaderQos rd;
  ASSERT_EQ(pub->get_datawriter_qos_from_profile(std::string("rotamag.") + r.role + ".writer", w),
            ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(sub->get_datareader_qos_from_profile(std::string("rotamag.") + r.role + ".reader", rd),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.reliability().kind, r.reliability);
  EXPECT_EQ(rd.reliability().kind, r.reliability);
  EXPECT_EQ(w.durability().kind, r.durability);
  EXPECT_EQ(rd.durability().kind, r.durability);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(rd.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, r.writer_depth);
  EXPECT_EQ(rd.history().depth, r.reader_depth);
  EXPECT_EQ(w.data_sharing().kind(), r.data_sharing);
  EXPECT_EQ(rd.data_sharing().kind(), r.data_sharing);
  // Pools sized to the history (Fast DDS would preallocate 100 samples: 120 MB for camera frames).
  EXPECT_LE(w.resource_limits().allocated_samples, 32);
  EXPECT_LE(rd.resource_limits().allocated_samples, 32);
  EXPECT_GE(w.resource_limits().max_samples_per_instance, r.writer_depth);
  EXPECT_GE(rd.resource_limits().max_samples_per_instance, r.reader_depth);
  if (r.reliability == fdds::RELIABLE_RELIABILITY_QOS) {
    // Tuned repair: heartbeats well under Fast DDS's 3 s default, prompt NACK / heartbeat responses.
    const auto& wt = w.reliable_writer_qos().times;
    EXPECT_LE(wt.heartbeatPeriod.to_ns(), 200000000);
    EXPECT_LE(wt.nackResponseDelay.to_ns(), 5000000);
    EXPECT_LE(rd.reliable_reader_qos().times.heartbeatResponseDelay.to_ns(), 5000000);
    EXPECT_GT(w.reliability().max_blocking_time.to_ns(), 0);
  }
}

// Operator commands: a writer lifespan bounds what a late joiner gets (docs/dds.md "Operator commands").
TEST_F(ProfilesTest, CommandWriterHasAFiveSecondLifespan) {
  Node node(testing::uniqueService("profiles"));
  fdds::Publisher* pub = node.participant()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  fdds::DataWriterQos w;
  ASSERT_EQ(pub->get_datawriter_qos_from_profile("rotamag.command.writer", w), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(w.lifespan().duration.to_ns(), 5000000000LL);
  fdds::DataWriterQos s;
  ASSERT_EQ(pub->get_datawriter_qos_from_profile("rotamag.setpoint.writer", s), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(s.lifespan().duration, eprosima::fastrtps::c_TimeInfinite);  // the others keep no old samples
  node.participant()->delete_publisher(pub);
}

INSTANTIATE_TEST_SUITE_P(
    AllRoles, RoleProfilesTest,
    ::testing::Values(
        RoleQos{"command", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 16, 16, fdds::OFF},
        RoleQos{"setpoint", fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 4, 4, fdds::OFF},
        RoleQos{"stream", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1, 1, fdds::OFF},
        RoleQos{"state", fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1, 32, fdds::OFF},
        RoleQos{"frame", fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 2, 2, fdds::OFF}),
    [](const ::testing::TestParamInfo<RoleQos>& i) { return std::string(i.param.role); });

}  // namespace
}  // namespace rotamag::dds
