// `rotamag stats` (issue 11 "Monitoring", docs/cli.md "stats"): Fast DDS statistics of a known publisher. This test
// writes a topic at 50 samples/s on absolute deadlines and a subscriber process reads it, both with
// ROTAMAG_DDS_STATISTICS=1 over UDP; `rotamag stats --json` must report the topic with 50 samples/s (from the writer's
// DATA_COUNT) within 5 %, a publication throughput consistent with that rate and the sample's CDR size, and a
// history-to-history latency.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rotamag/dds/node.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "support/lab_network.h"
#include "support/service_process.h"

using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

// The serialized size of one sample as it goes on the wire (CDR data plus the 4-byte encapsulation header).
uint32_t cdrSize(rotamag::msg::CoilState& s) {
  rotamag::msg::CoilStatePubSubType t;
  return t.getSerializedSizeProvider(&s)();
}

}  // namespace

TEST(Stats, ReportsAKnownPublisher) {
  const std::string scratch = scratchDir("Stats.KnownPublisher");
  auto env = ddsEnvironment();
  env["ROTAMAG_DDS_STATISTICS"] = "1";
  // UDP only, as between two hosts. With the shipped loopback profile (SHM + UDP on 127.0.0.1) Fast DDS 2.9 sends
  // every sample to a same-host reader twice, over SHM and over UDP loopback (seen in a capture of lo: ~50 DATA/s
  // of this topic on UDP while SHM delivers them), so DATA_COUNT is twice the write rate there (docs/dds.md
  // "Statistics").
  const std::string profiles = scratch + "/udp_only_profiles.xml";
  std::ofstream(profiles) << udpOnlyProfiles();
  env["ROTAMAG_DDS_PROFILES"] = profiles;
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const std::string topic = "rotamag/test/stats";
  rotamag::dds::Node node("stats-50hz");
  auto w = node.makeWriter<rotamag::msg::CoilStatePubSubType>(topic, "stream");
  std::atomic<bool> stop{false};
  rotamag::msg::CoilState st;
  const uint32_t sample_bytes = cdrSize(st);
  std::thread writer([&] {
    auto next = std::chrono::steady_clock::now();
    rotamag::msg::CoilState s;
    while (!stop) {
      w->write(s);
      next += 20ms;
      std::this_thread::sleep_until(next);
    }
  });
  // A subscriber in another process (a DataReader of this topic: DATA goes out, latency is measured there): this
  // test program again, running only Stats.DISABLED_Subscriber, a rotamag Node with statistics on.
  char self[4096] = {0};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  ServiceProcess subscriber("subscriber", {self, "--gtest_filter=Stats.DISABLED_Subscriber", "--gtest_also_run_disabled_tests"},
                            env, scratch + "/subscriber.log");
  std::this_thread::sleep_for(2s);  // matched and flowing before the window opens
  int status = 0;
  const std::string out = shellOutput(binDir() + "/rotamag stats --json --window 12 --topic " + topic + " 2>" + scratch +
                                          "/stats.err",
                                      &status);
  stop = true;
  writer.join();
  subscriber.stop();
  ASSERT_EQ(status, 0) << out << "\n" << subscriber.logTail();
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(out)) << out;
  ASSERT_EQ(j["topics"].size(), 1u) << out;
  const auto& t = j["topics"][0];
  EXPECT_EQ(t["topic"], topic);
  ASSERT_TRUE(t["samples_per_s"].is_number()) << out;
  const double rate = t["samples_per_s"].get<double>(), pub = t["publication_bytes_per_s"].get<double>();
  std::printf("stats --json: %s\n", t.dump().c_str());
  std::printf("stats: %s %.2f samples/s (writer: 50), publication %.0f B/s (%.1f B per sample; CDR size %u B), "
              "latency %s us\n",
              topic.c_str(), rate, pub, pub / rate, sample_bytes, t["latency_us"].dump().c_str());
  EXPECT_NEAR(rate, 50.0, 2.5);  // 5 %
  ASSERT_TRUE(t["latency_us"].is_object()) << out;
  const double mean = t["latency_us"]["mean"].get<double>();
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(mean, 50e3);  // a writer-to-reader latency on one host: well under the 20 ms sample period
  EXPECT_GE(t["latency_us"]["reports"].get<int>(), 1);
  // Publication throughput [B/s] over the sample rate: the bytes of one sample (its CDR size), within 25 %.
  EXPECT_NEAR(pub / rate, sample_bytes, 0.25 * sample_bytes);
  EXPECT_EQ(t["resent"], 0);  // best-effort: nothing is repaired
}

TEST(Stats, NoStatisticsSaysHowToEnableThem) {
  const std::string scratch = scratchDir("Stats.None");
  for (const auto& [k, v] : ddsEnvironment()) setenv(k.c_str(), v.c_str(), 1);
  unsetenv("ROTAMAG_DDS_STATISTICS");
  rotamag::dds::Node node("stats-off");
  auto w = node.makeWriter<rotamag::msg::CoilStatePubSubType>("rotamag/test/stats_off", "stream");
  int status = 0;
  shellOutput(binDir() + "/rotamag stats --window 3 --topic rotamag/test/stats_off >/dev/null 2>" + scratch + "/err",
              &status);
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = shellOutput("cat " + scratch + "/err");
  EXPECT_NE(err.find("ROTAMAG_DDS_STATISTICS=1"), std::string::npos) << err;
}

// The subscriber of ReportsAKnownPublisher (started by it as a process): reads the topic for at most 60 s.
TEST(Stats, DISABLED_Subscriber) {
  rotamag::dds::shutdown::install();  // SIGTERM from the test ends the loop below
  rotamag::dds::Node node("stats-subscriber");
  std::atomic<int> n{0};
  auto r = node.makeReader<rotamag::msg::CoilStatePubSubType>("rotamag/test/stats", "stream",
                                                              [&](const rotamag::msg::CoilState&, const auto&) { ++n; });
  for (int i = 0; i < 600 && !rotamag::dds::shutdown::requested(); ++i) std::this_thread::sleep_for(100ms);
  std::printf("subscriber: %d samples\n", n.load());
}
