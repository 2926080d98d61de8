// rotamag hz statistics (services/cli/topic_rate.h) on synthetic arrivals with a known answer.
#include <gtest/gtest.h>

#include <algorithm>

#include "topic_rate.h"

namespace {

using rotamag::cli::Arrival;
using rotamag::cli::writerRates;

TEST(TopicRate, RateFromSequenceNumbersIgnoresLossAndReceptionJitter) {
  // A 50 Hz writer; every 10th sample lost; reception delayed by a pseudo-random 0..4 ms.
  std::vector<Arrival> a;
  const int64_t t0 = 1'700'000'000'000'000'000LL;
  for (uint64_t seq = 1; seq <= 251; ++seq) {
    if (seq % 10 == 0) continue;
    const int64_t src = t0 + static_cast<int64_t>(seq - 1) * 20'000'000;
    const int64_t delay = static_cast<int64_t>((seq * 7919) % 5) * 1'000'000;
    a.push_back({"w1", seq, src, src + 300'000 + delay});
  }
  const auto r = writerRates(a);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].rate_hz, 50.0, 1e-9);
  EXPECT_EQ(r[0].lost, 25u);
  EXPECT_EQ(r[0].gaps, 25u);
  EXPECT_EQ(r[0].samples, 226u);
  EXPECT_EQ(r[0].first_sequence, 1u);
  EXPECT_EQ(r[0].last_sequence, 251u);
  // Received: 225 intervals over the reception span, ~ (226-1)/5.0 s.
  const double span = (a.back().reception_ns - a.front().reception_ns) * 1e-9;
  EXPECT_NEAR(r[0].received_hz, 225.0 / span, 1e-9);
  EXPECT_GT(r[0].jitter_s, 0.0);
  double min_interval = 1e9, max_interval = 0;
  for (size_t i = 1; i < a.size(); ++i) {
    const double d = (a[i].reception_ns - a[i - 1].reception_ns) * 1e-9;
    min_interval = std::min(min_interval, d);
    max_interval = std::max(max_interval, d);
  }
  EXPECT_NEAR(r[0].min_interval_s, min_interval, 1e-12);
  EXPECT_NEAR(r[0].max_interval_s, max_interval, 1e-12);
  EXPECT_GT(max_interval, 0.039);  // a lost sample doubles an interval
}

TEST(TopicRate, WritersAreSeparatedAndOneSampleGivesNoRate) {
  std::vector<Arrival> a = {{"a", 5, 0, 10}, {"b", 1, 0, 20}, {"a", 7, 100'000'000, 100'000'010}};
  const auto r = writerRates(a);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].writer, "a");
  EXPECT_NEAR(r[0].rate_hz, 20.0, 1e-9);  // 2 sequence steps in 0.1 s
  EXPECT_EQ(r[0].lost, 1u);
  EXPECT_EQ(r[1].writer, "b");
  EXPECT_EQ(r[1].rate_hz, 0.0);
}

}  // namespace
