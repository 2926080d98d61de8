// Node, Writer, Reader over real Fast DDS (loopback profile): exchange, stamping, health, durability,
// unmatching on deletion, and the errors a service gets for bad roles / domains / profiles.
#include <algorithm>
#include <atomic>
#include <ctime>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/camera.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/coil.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/device.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/health.h"
#include "rotamag/msg/healthPubSubTypes.h"

namespace rotamag::dds {
namespace {

using namespace std::chrono_literals;
using testing::DdsTest;
using testing::eventually;
using testing::uniqueService;
using testing::uniqueTopic;
using rotamag::msg::CoilCommand;
using rotamag::msg::CoilCommandPubSubType;
using rotamag::msg::VelocityCommand;
using rotamag::msg::VelocityCommandPubSubType;

class NodeTest : public DdsTest {};

TEST_F(NodeTest, TwoNodesExchangeStreamAndCommandWithSeqAndStamp) {
  Node a(uniqueService("test-a"));
  Node b(uniqueService("test-b"));
  EXPECT_EQ(a.domain(), testing::testDomain());

  const std::string coil_topic = uniqueTopic("coil");
  const std::string vel_topic = uniqueTopic("velocity");
  auto coil_w = a.makeWriter<CoilCommandPubSubType>(coil_topic, "stream");
  std::vector<CoilCommand> got_coil;
  std::mutex m;
  auto coil_r = b.makeReader<CoilCommandPubSubType>(coil_topic, "stream",
                                                    [&](const CoilCommand& c, const eprosima::fastdds::dds::SampleInfo&) {
                                                      std::lock_guard<std::mutex> lock(m);
                                                      got_coil.push_back(c);
                                                    });
  auto vel_w = b.makeWriter<VelocityCommandPubSubType>(vel_topic, "command");
  auto vel_r = a.makeReader<VelocityCommandPubSubType>(vel_topic, "command");
  ASSERT_TRUE(coil_w->waitForMatch(5s));
  ASSERT_TRUE(coil_r->waitForMatch(5s));
  ASSERT_TRUE(vel_w->waitForMatch(5s));
  ASSERT_TRUE(vel_r->waitForMatch(5s));
  EXPECT_EQ(coil_w->matched(), 1);

  // Stream (best effort): send one sample at a time and wait for it, so keep-last 1 never overwrites.
  const int64_t before = nowNs();
  for (int i = 0; i < 3; ++i) {
    CoilCommand c;
    c.current({0.5 * i, -1.25, 2.0});
    c.current_rate({10.0, 0.0, -3.0});
    c.enabled(true);
    ASSERT_TRUE(coil_w->write(c));
    EXPECT_EQ(c.header().seq(), static_cast<uint64_t>(i + 1));  // the writer stamped the caller's sample
    ASSERT_TRUE(coil_r->waitForSample(5s, static_cast<uint64_t>(i)).has_value());
  }
  const int64_t after = nowNs();
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_EQ(got_coil.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(got_coil[i].header().seq(), static_cast<uint64_t>(i + 1));
      EXPECT_GE(got_coil[i].header().stamp_ns(), before);
      EXPECT_LE(got_coil[i].header().stamp_ns(), after);
      EXPECT_DOUBLE_EQ(got_coil[i].current()[0], 0.5 * i);
      EXPECT_DOUBLE_EQ(got_coil[i].current()[1], -1.25);
      EXPECT_DOUBLE_EQ(got_coil[i].current_rate()[2], -3.0);
      EXPECT_TRUE(got_coil[i].enabled());
    }
  }
  EXPECT_EQ(coil_w->written(), 3u);
  EXPECT_EQ(coil_r->received(), 3u);
  EXPECT_EQ(b.counter("received"), 3u);

  // Command (reliable, keep-last 16): a burst of 10 all arrives, in order; a caller's stamp is kept.
  for (int i = 0; i < 10; ++i) {
    VelocityCommand v;
    v.device_id("helix0");
    v.velocity().x(1e-6 * i);
    if (i == 0) v.header().stamp_ns(42);
    ASSERT_TRUE(vel_w->write(v));
  }
  ASSERT_TRUE(eventually([&] { return vel_r->received() == 10; }, 5s));
  auto last = vel_r->latest();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->header().seq(), 10u);
  EXPECT_EQ(last->device_id().to_string(), "helix0");
  EXPECT_DOUBLE_EQ(last->velocity().x(), 9e-6);
  EXPECT_EQ(a.counter("write_failures"), 0u);
  EXPECT_EQ(b.counter("write_failures"), 0u);
}

TEST_F(NodeTest, FirstSampleKeepsCallerStamp) {
  Node a(uniqueService("stamp-a"));
  Node b(uniqueService("stamp-b"));
  const std::string t = uniqueTopic("stamp");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "command");
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "command");
  ASSERT_TRUE(w->waitForMatch(5s));
  ASSERT_TRUE(r->waitForMatch(5s));
  VelocityCommand v;
  v.header().stamp_ns(123456789);
  ASSERT_TRUE(w->write(v));
  auto got = r->waitForSample(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->header().stamp_ns(), 123456789);
  EXPECT_EQ(got->header().seq(), 1u);
}

TEST_F(NodeTest, CameraFrameOfFullSizeArrivesIntact) {
  Node a(uniqueService("frame-a"));
  Node b(uniqueService("frame-b"));
  const std::string t = uniqueTopic("frame");
  auto w = a.makeWriter<rotamag::msg::CameraFramePubSubType>(t, "frame");
  auto r = b.makeReader<rotamag::msg::CameraFramePubSubType>(t, "frame");
  ASSERT_TRUE(w->waitForMatch(5s));
  ASSERT_TRUE(r->waitForMatch(5s));
  rotamag::msg::CameraFrame f;
  f.camera_id("camera0");
  f.width(1280);
  f.height(960);
  f.encoding("mono8");
  f.data().resize(1280u * 960u);
  for (std::size_t i = 0; i < f.data().size(); ++i) f.data()[i] = static_cast<uint8_t>((i * 7u) & 0xffu);
  ASSERT_TRUE(w->write(f));
  auto got = r->waitForSample(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->width(), 1280u);
  ASSERT_EQ(got->data().size(), 1280u * 960u);
  EXPECT_EQ(got->data(), f.data());
}

TEST_F(NodeTest, HealthCarriesCountersAndLastError) {
  const std::string name_a = uniqueService("health-a");
  Node a(name_a);
  Node b(uniqueService("health-b"));
  std::mutex m;
  std::vector<rotamag::msg::Health> from_a;
  auto r = b.makeReader<rotamag::msg::HealthPubSubType>(
      topic::kHealth, "state", [&](const rotamag::msg::Health& h, const eprosima::fastdds::dds::SampleInfo&) {
        if (h.service().to_string() != name_a) return;  // other services (other tests) share the topic
        std::lock_guard<std::mutex> lock(m);
        from_a.push_back(h);
      });
  a.count("zeta", 2);
  a.count("alpha", 5);
  a.count("alpha");
  a.setState(HealthState::kOk);
  a.reportError("coil x over current limit");
  EXPECT_EQ(a.state(), HealthState::kOk);

  auto has_error = [&] {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& h : from_a) {
      if (h.error_count() == 1) return true;
    }
    return false;
  };
  ASSERT_TRUE(eventually(has_error, 5s));
  rotamag::msg::Health h;
  {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& s : from_a) {
      if (s.error_count() == 1) h = s;
    }
  }
  EXPECT_EQ(h.pid(), static_cast<uint32_t>(::getpid()));
  EXPECT_EQ(h.state(), rotamag::msg::HEALTH_OK);
  EXPECT_EQ(h.last_error().to_string(), "coil x over current limit");
  ASSERT_GE(h.counters().size(), 2u);
  // Sorted by name: alpha before zeta.
  std::vector<std::string> names;
  for (const auto& c : h.counters()) names.push_back(c.name().to_string());
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  auto value = [&](const std::string& n) -> int64_t {
    for (const auto& c : h.counters()) {
      if (c.name().to_string() == n) return static_cast<int64_t>(c.value());
    }
    return -1;
  };
  EXPECT_EQ(value("alpha"), 6);
  EXPECT_EQ(value("zeta"), 2);
  EXPECT_GT(h.header().seq(), 0u);
  EXPECT_GT(h.header().stamp_ns(), 0);
}

TEST_F(NodeTest, HealthKeepsAtMost32Counters) {
  const std::string name_a = uniqueService("many-a");
  Node a(name_a);
  Node b(uniqueService("many-b"));
  for (int i = 0; i < 40; ++i) a.count("c" + std::to_string(100 + i));
  std::mutex m;
  std::optional<rotamag::msg::Health> got;
  auto r = b.makeReader<rotamag::msg::HealthPubSubType>(
      topic::kHealth, "state", [&](const rotamag::msg::Health& h, const eprosima::fastdds::dds::SampleInfo&) {
        if (h.service().to_string() != name_a) return;
        std::lock_guard<std::mutex> lock(m);
        got = h;
      });
  a.publishHealthNow();
  ASSERT_TRUE(eventually([&] { std::lock_guard<std::mutex> lock(m); return got.has_value(); }, 5s));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(got->counters().size(), 32u);
  EXPECT_EQ(got->counters()[0].name().to_string(), "c100");
}

TEST_F(NodeTest, TransientLocalStateReachesLateJoiner) {
  Node a(uniqueService("latched-a"));
  const std::string t = uniqueTopic("calibration");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "state");
  VelocityCommand first;
  first.device_id("old");
  ASSERT_TRUE(w->write(first));
  VelocityCommand v;
  v.device_id("latched");
  v.velocity().z(-2.5e-6);
  ASSERT_TRUE(w->write(v));  // keep-last 1: only this one is kept for late joiners

  Node b(uniqueService("latched-b"));  // joins after the writes
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "state");
  auto got = r->waitForSample(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->device_id().to_string(), "latched");
  EXPECT_DOUBLE_EQ(got->velocity().z(), -2.5e-6);
  EXPECT_EQ(got->header().seq(), 2u);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(r->received(), 1u);
}

// Operator commands are transient-local (docs/dds.md "Operator commands"): a reader that matches after the write
// still gets it, and can tell it was written before its Node started.
TEST_F(NodeTest, TransientLocalCommandReachesLateJoiner) {
  Node a(uniqueService("latecmd-a"));
  const std::string t = uniqueTopic("latecmd");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "command");
  VelocityCommand v;
  v.device_id("before");
  ASSERT_TRUE(w->write(v));
  std::this_thread::sleep_for(20ms);  // the source timestamp is strictly before b's start
  Node b(uniqueService("latecmd-b"));
  std::mutex m;
  std::vector<bool> before_start;
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "command", [&](const VelocityCommand&, const auto& info) {
    std::lock_guard<std::mutex> l(m);
    before_start.push_back(b.writtenBeforeStart(info));
  });
  ASSERT_TRUE(r->waitForMatch(5s));
  auto got = r->waitForSample(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->device_id().to_string(), "before");
  v.device_id("after");
  ASSERT_TRUE(w->write(v));
  ASSERT_TRUE(r->waitForSample(5s, 1).has_value());
  EXPECT_TRUE(w->waitForAcknowledgments(5s));
  ASSERT_TRUE(eventually([&] { std::lock_guard<std::mutex> l(m); return before_start.size() == 2u; }, 5s));
  std::lock_guard<std::mutex> l(m);
  EXPECT_TRUE(before_start[0]);
  EXPECT_FALSE(before_start[1]);
}

TEST_F(NodeTest, CommandWrittenBeforeStartIsDroppedAndCounted) {
  Node a(uniqueService("dropcmd-a"));
  const std::string t = uniqueTopic("dropcmd");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "command");
  VelocityCommand v;
  ASSERT_TRUE(w->write(v));
  std::this_thread::sleep_for(20ms);
  Node b(uniqueService("dropcmd-b"));
  std::atomic<int> acted{0};
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "command", [&](const VelocityCommand&, const auto& info) {
    if (b.dropIfWrittenBeforeStart(info, "velocity command")) return;
    ++acted;
  });
  ASSERT_TRUE(r->waitForMatch(5s));
  ASSERT_TRUE(r->waitForSample(5s).has_value());
  EXPECT_TRUE(eventually([&] { return b.counter("commands_from_before_start") == 1u; }, 5s));
  EXPECT_EQ(acted.load(), 0);
  ASSERT_TRUE(w->write(v));
  EXPECT_TRUE(eventually([&] { return acted.load() == 1; }, 5s));
  EXPECT_EQ(b.counter("commands_from_before_start"), 1u);
}

// Lock-step reader gate (Node::awaitCounts): a sample written before the reader matched is re-based once; a
// sample for the next tick that has already arrived (peers answer a tick concurrently) must not undo that re-base,
// or the reader is one short at the next tick and waits out the give-up again (the magnet bench's stall, stop 21).
TEST_F(NodeTest, LockstepReBaseSurvivesASampleThatArrivedEarly) {
  ::setenv("ROTAMAG_CLOCK", "sim", 1);
  Node a(uniqueService("gate-a"));
  const std::string t = uniqueTopic("gate");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "stream");
  VelocityCommand v;
  ASSERT_TRUE(w->write(v));  // before any reader: never seen by b
  Node b(uniqueService("gate-b"));
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "stream");
  ASSERT_TRUE(r->waitForMatch(5s));
  ASSERT_TRUE(w->waitForMatch(5s));
  const std::atomic<bool> no_stop{false};
  EXPECT_EQ(b.awaitCounts({{t, 1}}, 50ms, &no_stop), 1) << "the missed sample is re-based";
  // Tick k's totals promise 2; the sample of tick k+1 is already here too.
  ASSERT_TRUE(w->write(v));
  ASSERT_TRUE(w->write(v));
  ASSERT_TRUE(eventually([&] { return r->received() == 2u; }, 5s));
  EXPECT_EQ(b.awaitCounts({{t, 2}}, 50ms, &no_stop), 0);
  // Tick k+1's totals: 3 written, 2 of them seen, 1 re-based: nothing is missing.
  EXPECT_EQ(b.awaitCounts({{t, 3}}, 50ms, &no_stop), 0) << "the early sample undid the re-base";
  ::unsetenv("ROTAMAG_CLOCK");
}

TEST_F(NodeTest, DeletingNodeUnmatchesPeerPromptly) {
  Node a(uniqueService("stay"));
  const std::string t = uniqueTopic("unmatch");
  auto w = a.makeWriter<CoilCommandPubSubType>(t, "stream");
  std::unique_ptr<Reader<CoilCommand>> r;
  {
    auto b = std::make_unique<Node>(uniqueService("leave"));
    r = b->makeReader<CoilCommandPubSubType>(t, "stream");
    ASSERT_TRUE(w->waitForMatch(5s));
    b.reset();  // the Reader object outlives its Node on purpose
  }
  EXPECT_EQ(r->matched(), 0);
  // Bounded by 2 s: the lease is 3 s, so passing proves the peer was told (not timed out).
  EXPECT_TRUE(eventually([&] { return w->matched() == 0; }, 2s));
  r.reset();  // must not touch the deleted Node
}

TEST_F(NodeTest, DeletingReaderUnmatchesPeerPromptly) {
  Node a(uniqueService("w-side"));
  Node b(uniqueService("r-side"));
  const std::string t = uniqueTopic("reader-gone");
  auto w = a.makeWriter<VelocityCommandPubSubType>(t, "command");
  auto r = b.makeReader<VelocityCommandPubSubType>(t, "command");
  ASSERT_TRUE(w->waitForMatch(5s));
  r.reset();
  EXPECT_TRUE(eventually([&] { return w->matched() == 0; }, 2s));
  // A new reader on the same topic in the same Node still works (topic reused).
  auto r2 = b.makeReader<VelocityCommandPubSubType>(t, "command");
  ASSERT_TRUE(w->waitForMatch(5s));
  VelocityCommand v;
  ASSERT_TRUE(w->write(v));
  EXPECT_TRUE(r2->waitForSample(5s).has_value());
}

TEST_F(NodeTest, WriterOutlivingNodeRefusesToWrite) {
  std::unique_ptr<Writer<VelocityCommand>> w;
  {
    Node a(uniqueService("short"));
    w = a.makeWriter<VelocityCommandPubSubType>(uniqueTopic("orphan"), "command");
  }
  VelocityCommand v;
  EXPECT_FALSE(w->write(v));
  EXPECT_EQ(w->matched(), 0);
}

TEST_F(NodeTest, UnknownRoleIsRejected) {
  Node a(uniqueService("roles"));
  try {
    a.makeWriter<CoilCommandPubSubType>(uniqueTopic("role"), "fast");
    FAIL() << "unknown role accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("command, setpoint, stream, state, frame"), std::string::npos);
  }
  EXPECT_THROW(a.makeReader<CoilCommandPubSubType>(uniqueTopic("role"), "Stream"), std::invalid_argument);
  EXPECT_THROW(a.makeReader<CoilCommandPubSubType>(uniqueTopic("role"), ""), std::invalid_argument);
}

TEST_F(NodeTest, TopicNameWithTwoTypesIsRejected) {
  Node a(uniqueService("types"));
  const std::string t = uniqueTopic("typed");
  auto w = a.makeWriter<CoilCommandPubSubType>(t, "stream");
  auto w2 = a.makeWriter<CoilCommandPubSubType>(t, "stream");  // same type: topic reused
  EXPECT_THROW(a.makeReader<VelocityCommandPubSubType>(t, "stream"), std::invalid_argument);
}

TEST_F(NodeTest, DomainFromEnvironmentValidates) {
  ::unsetenv("ROTAMAG_DOMAIN_ID");
  EXPECT_EQ(domainFromEnvironment(), 0);
  ::setenv("ROTAMAG_DOMAIN_ID", "", 1);
  EXPECT_EQ(domainFromEnvironment(), 0);
  ::setenv("ROTAMAG_DOMAIN_ID", "7", 1);
  EXPECT_EQ(domainFromEnvironment(), 7);
  ::setenv("ROTAMAG_DOMAIN_ID", "232", 1);
  EXPECT_EQ(domainFromEnvironment(), 232);
  for (const char* bad : {"233", "-1", "abc", "1.5", " 3", "3x", "99999999999999999999"}) {
    ::setenv("ROTAMAG_DOMAIN_ID", bad, 1);
    try {
      domainFromEnvironment();
      ADD_FAILURE() << "accepted ROTAMAG_DOMAIN_ID=" << bad;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("ROTAMAG_DOMAIN_ID"), std::string::npos) << what;
      EXPECT_NE(what.find("0..232"), std::string::npos) << what;
    }
  }
}

TEST_F(NodeTest, NodeRejectsBadDomain) {
  ::setenv("ROTAMAG_DOMAIN_ID", "300", 1);
  EXPECT_THROW(Node(uniqueService("bad-domain")), std::runtime_error);
}

TEST_F(NodeTest, NodeRejectsUnknownParticipantProfile) {
  ::setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", "rotamag.participant.nope", 1);
  try {
    Node n(uniqueService("bad-profile"));
    FAIL() << "unknown profile accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rotamag.participant.nope"), std::string::npos) << e.what();
  }
}

TEST_F(NodeTest, NodeRejectsMissingProfilesFile) {
  ::setenv("ROTAMAG_DDS_PROFILES", "/nonexistent/rotamag_profiles.xml", 1);
  EXPECT_EQ(profilesFile(), "/nonexistent/rotamag_profiles.xml");
  EXPECT_THROW(Node(uniqueService("no-file")), std::runtime_error);
}

TEST(NowNs, IsRealtimeEpochNanoseconds) {
  struct timespec ts {};
  clock_gettime(CLOCK_REALTIME, &ts);
  const int64_t ref = static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
  const int64_t t = nowNs();
  EXPECT_GE(t, ref);
  EXPECT_LT(t - ref, 1000000000LL);  // same clock, not a monotonic one (which would be far off)
}

}  // namespace
}  // namespace rotamag::dds
