// Exclusive ownership on the setpoint topics (rotamag/dds/topic_ownership.h, issue 12's hot standby): a reader
// hears the strongest writer only; when that writer falls silent, the missed deadline hands the instance to the
// next-strongest writer's next sample; when the stronger one writes again it takes the instance back. A reader
// with Fast DDS defaults (shared ownership, an outside tool) does not match: nothing but an exclusive writer
// can reach a drive. Real topic name (the ownership is per topic) on domains outside 200..230, one per case
// (test_topic_timing.cpp uses other topics on them).
#include <atomic>
#include <string>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/topic_ownership.h"
#include "rotamag/dds/topic_timing.h"
#include "rotamag/msg/magnet.h"
#include "rotamag/msg/magnetPubSubTypes.h"

namespace rotamag::dds {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::uniqueService;
namespace fdds = eprosima::fastdds::dds;

class TopicOwnershipTest : public testing::DdsTest {
 protected:
  void SetUp() override {
    DdsTest::SetUp();
    ::setenv("ROTAMAG_DOMAIN_ID", "231", 1);
  }
};

TEST(TopicOwnership, SetpointsAreExclusiveOtherTopicsShared) {
  EXPECT_TRUE(exclusiveOwnership(topic::kFieldSetpoint));
  EXPECT_TRUE(exclusiveOwnership(topic::kMagnetSetpoint));
  EXPECT_FALSE(exclusiveOwnership(topic::kCoilCommand));
  EXPECT_FALSE(exclusiveOwnership(topic::kDevicePose));
}

TEST_F(TopicOwnershipTest, StrongestWriterHeardSilenceHandsOverAndItTakesBack) {
  Node primary(uniqueService("own-primary"));
  Node standby(uniqueService("own-standby"));
  Node drive(uniqueService("own-drive"));
  auto wp = primary.makeWriter<msg::MagnetSetpointPubSubType>(topic::kMagnetSetpoint, "setpoint");
  auto ws = standby.makeWriter<msg::MagnetSetpointPubSubType>(topic::kMagnetSetpoint, "setpoint");
  ASSERT_TRUE(wp->setOwnershipStrength(20));
  ASSERT_TRUE(ws->setOwnershipStrength(10));
  std::atomic<int> from_primary{0}, from_standby{0};
  std::atomic<bool> standby_heard{false};
  auto r = drive.makeReader<msg::MagnetSetpointPubSubType>(
      topic::kMagnetSetpoint, "setpoint", [&](const msg::MagnetSetpoint& m, const fdds::SampleInfo&) {
        if (m.device_id().to_string() == "primary") ++from_primary;
        if (m.device_id().to_string() == "standby") {
          ++from_standby;
          standby_heard = true;
        }
      });
  ASSERT_TRUE(wp->waitForMatch(5s));
  ASSERT_TRUE(ws->waitForMatch(5s));
  msg::MagnetSetpoint p, s;
  p.device_id("primary");
  s.device_id("standby");
  // The primary owns the instance first (a standby sample arriving before any primary one would be heard). It
  // writes until the drive hears it: the writers' matches above may be another test's reader on this domain.
  ASSERT_TRUE(eventually(
      [&] {
        wp->write(p);
        std::this_thread::sleep_for(20ms);
        return from_primary.load() > 0;
      },
      10s));
  ASSERT_TRUE(r->waitForMatch(10s, 2)) << "the drive's reader did not match both planners";
  // Both write at 100 Hz: only the primary is heard - unless this loaded machine stalled the test past a
  // deadline (the drive counts each silence), which hands over by design.
  const std::string missed = std::string("deadline_missed:") + topic::kMagnetSetpoint;
  auto bothWrite = [&](int n) {
    for (int i = 0; i < n; ++i) {
      wp->write(p);
      ws->write(s);
      std::this_thread::sleep_for(10ms);
    }
  };
  uint64_t misses = drive.counter(missed);
  bothWrite(50);
  EXPECT_GT(from_primary.load(), 20);
  if (drive.counter(missed) == misses)
    EXPECT_EQ(from_standby.load(), 0) << "a weaker writer was heard while the stronger one wrote";

  // The primary falls silent: the standby is heard after the deadline, not before it.
  const auto silent_at = std::chrono::steady_clock::now();
  double handed_over_s = -1;
  for (int i = 0; i < 50 && handed_over_s < 0; ++i) {
    ws->write(s);
    std::this_thread::sleep_for(20ms);
    if (standby_heard) handed_over_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_at).count();
  }
  ASSERT_GT(handed_over_s, 0) << "the standby was never heard after the primary fell silent";
  std::printf("[ownership] standby heard %.3f s after the primary's last sample (deadline %.3f s)\n", handed_over_s,
              std::chrono::duration<double>(topicTiming(topic::kMagnetSetpoint).deadline).count());
  EXPECT_GE(handed_over_s, 0.9 * std::chrono::duration<double>(topicTiming(topic::kMagnetSetpoint).deadline).count());

  // The primary writes again: it is heard and the standby is not.
  bothWrite(10);
  const int standby_before = from_standby.load(), primary_before = from_primary.load();
  misses = drive.counter(missed);
  bothWrite(50);
  EXPECT_GT(from_primary.load(), primary_before + 20);
  if (drive.counter(missed) == misses)
    EXPECT_EQ(from_standby.load(), standby_before) << "the standby kept the instance after the primary came back";
}

TEST_F(TopicOwnershipTest, SharedReaderDoesNotMatchASetpointWriter) {
  ::setenv("ROTAMAG_DOMAIN_ID", "232", 1);  // apart from the case above (231): its writers match only its reader
  Node planner(uniqueService("own-planner"));
  Node tool(uniqueService("own-tool"));
  auto w = planner.makeWriter<msg::MagnetSetpointPubSubType>(topic::kMagnetSetpoint, "setpoint");
  fdds::TypeSupport type(new msg::MagnetSetpointPubSubType());
  ASSERT_EQ(type.register_type(tool.participant()), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::Topic* t = tool.participant()->create_topic(topic::kMagnetSetpoint, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(t, nullptr);
  fdds::Subscriber* sub = tool.participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub, nullptr);
  fdds::DataReader* shared = sub->create_datareader(t, fdds::DATAREADER_QOS_DEFAULT);
  fdds::DataReaderQos exclusive_qos = fdds::DATAREADER_QOS_DEFAULT;
  exclusive_qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  fdds::DataReader* exclusive = sub->create_datareader(t, exclusive_qos);
  ASSERT_NE(shared, nullptr);
  ASSERT_NE(exclusive, nullptr);
  auto matched = [](fdds::DataReader* r) {
    fdds::SubscriptionMatchedStatus s;
    r->get_subscription_matched_status(s);
    return s.current_count;
  };
  // The exclusive reader matches (so discovery has run); the shared one stays unmatched.
  // (>= 1: the other case of this file may run beside it on the same domain and topic.)
  ASSERT_TRUE(eventually([&] { return matched(exclusive) >= 1; }, 5s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(matched(shared), 0);
  EXPECT_GE(w->matched(), 1);
}

}  // namespace
}  // namespace rotamag::dds
