// Deadline and liveliness on the topics whose silence means something (rotamag/dds/topic_timing.h, issue 12):
// a reader on the wall clock counts each silence of a flowing stream once, a writer whose loop stops writing is
// reported lost while its process lives on, and a reader with Fast DDS's default QoS (an outside tool) still
// matches a writer that offers them. Real topic names (the timing is per topic), so each case has a domain of its
// own outside the range of the other unit tests (200..230).
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/topic_timing.h"
#include "rotamag/msg/coil.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"

namespace rotamag::dds {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::uniqueService;
namespace fdds = eprosima::fastdds::dds;

class TopicTimingTest : public testing::DdsTest {
 protected:
  void onDomain(int domain) { ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(domain).c_str(), 1); }
};

// Writes `n` samples `period` apart.
template <class W, class T>
void writeFor(W& w, T& sample, int n, std::chrono::milliseconds period) {
  for (int i = 0; i < n; ++i) {
    w.write(sample);
    std::this_thread::sleep_for(period);
  }
}

TEST(TopicTiming, ShippedValuesAreThreeNominalPeriodsSetpointsTwo) {
  // planner.yaml rate_hz 50, cameras frame_rate 30, drive status_rate_hz 50 (the shipped configs). Setpoints:
  // 2 periods, so a standby planner takes over inside the drive's 80 ms watchdog (topic_timing.cpp).
  EXPECT_EQ(topicTiming(topic::kFieldSetpoint).deadline, 40ms);
  EXPECT_EQ(topicTiming(topic::kMagnetSetpoint).deadline, 40ms);
  EXPECT_EQ(topicTiming(topic::kDevicePose).deadline, 100ms);
  EXPECT_EQ(topicTiming(topic::kDriveStatus).liveliness_lease, 60ms);
  EXPECT_EQ(topicTiming(topic::kMagnetDriveStatus).liveliness_lease, 60ms);
  EXPECT_EQ(topicTiming(topic::kCoilCommand).deadline.count(), 0);
  EXPECT_EQ(topicTiming(topic::kHealth).liveliness_lease.count(), 0);
}

TEST_F(TopicTimingTest, SetpointSilenceCountedOncePerSilence) {
  onDomain(231);
  Node planner(uniqueService("timing-planner"));
  Node drive(uniqueService("timing-drive"));
  auto w = planner.makeWriter<msg::RotatingFieldSetpointPubSubType>(topic::kFieldSetpoint, "setpoint");
  auto r = drive.makeReader<msg::RotatingFieldSetpointPubSubType>(topic::kFieldSetpoint, "setpoint");
  ASSERT_TRUE(w->waitForMatch(5s));
  ASSERT_TRUE(r->waitForMatch(5s));
  const std::string counter = std::string("deadline_missed:") + topic::kFieldSetpoint;
  EXPECT_EQ(drive.counter(counter), 0u);  // nothing flowed yet: no silence to report

  msg::RotatingFieldSetpoint sp;
  sp.enable(true);
  writeFor(*w, sp, 30, 10ms);  // 100 Hz for 0.3 s
  ASSERT_TRUE(r->received() > 0);
  // Silent now: one count within a bounded wait, and no more however long the silence lasts.
  ASSERT_TRUE(eventually([&] { return drive.counter(counter) >= 1; }, 5s));
  const uint64_t after_first = drive.counter(counter);
  std::this_thread::sleep_for(600ms);  // ten deadlines of silence
  EXPECT_EQ(drive.counter(counter), after_first);
  // Flowing again, then silent again: the second silence is counted.
  writeFor(*w, sp, 20, 10ms);
  EXPECT_TRUE(eventually([&] { return drive.counter(counter) >= after_first + 1; }, 5s));
  EXPECT_EQ(drive.counter(std::string("incompatible_qos:") + topic::kFieldSetpoint), 0u);
}

TEST_F(TopicTimingTest, StoppedWriterLosesLivelinessWhileItsProcessLives) {
  onDomain(232);
  Node drive(uniqueService("timing-drive"));
  Node planner(uniqueService("timing-planner"));
  auto w = drive.makeWriter<msg::DriveStatusPubSubType>(topic::kDriveStatus, "stream");
  auto r = planner.makeReader<msg::DriveStatusPubSubType>(topic::kDriveStatus, "stream");
  ASSERT_TRUE(w->waitForMatch(5s));
  ASSERT_TRUE(r->waitForMatch(5s));
  const std::string counter = std::string("liveliness_lost:") + topic::kDriveStatus;
  msg::DriveStatus st;
  writeFor(*w, st, 30, 10ms);
  ASSERT_TRUE(r->received() > 0);
  // The drive's participant is alive (same process, its DDS threads run), only its loop stopped writing:
  // MANUAL_BY_TOPIC liveliness is lost after the 60 ms lease.
  EXPECT_TRUE(eventually([&] { return planner.counter(counter) >= 1; }, 5s));
  EXPECT_EQ(r->matched(), 1);  // lost liveliness is not unmatching: the writer comes back when it writes
  const uint64_t lost = planner.counter(counter);
  writeFor(*w, st, 20, 10ms);
  EXPECT_TRUE(eventually([&] { return planner.counter(counter) >= lost + 1; }, 5s));
}

// (The setpoint topics are exclusive-ownership too, which a default reader does not match by design:
// test_topic_ownership.cpp. The pose stream offers a deadline and is shared.)
TEST_F(TopicTimingTest, DefaultQosReaderStillMatches) {
  onDomain(232);
  Node localization(uniqueService("timing-localization"));
  Node tool(uniqueService("timing-tool"));
  auto w = localization.makeWriter<msg::DevicePosePubSubType>(topic::kDevicePose, "stream");
  // An outside tool: Fast DDS defaults (deadline infinite, automatic liveliness, best effort).
  fdds::TypeSupport type(new msg::DevicePosePubSubType());
  ASSERT_EQ(type.register_type(tool.participant()), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::Topic* t = tool.participant()->create_topic(topic::kDevicePose, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(t, nullptr);
  fdds::Subscriber* sub = tool.participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub, nullptr);
  fdds::DataReader* r = sub->create_datareader(t, fdds::DATAREADER_QOS_DEFAULT);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(eventually(
      [&] {
        fdds::SubscriptionMatchedStatus s;
        r->get_subscription_matched_status(s);
        return s.current_count == 1;
      },
      5s));
  EXPECT_TRUE(w->waitForMatch(5s));
}

}  // namespace
}  // namespace rotamag::dds
