// rotamag stats' decoding of Fast DDS statistics samples: payloads built by Fast CDR's own serializer (an encoder
// not written here) in both byte orders, as the statistics DataWriters send them; and the per-topic aggregation.
#include <array>
#include <cstring>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include "stats_samples.h"

using namespace rotamag::cli;

namespace {

std::array<uint8_t, 16> guid(uint8_t seed) {
  std::array<uint8_t, 16> g;
  for (size_t i = 0; i < 16; ++i) g[i] = static_cast<uint8_t>(seed + 7 * i);
  return g;
}

// Serializes with Fast CDR: encapsulation header, then the members (GUIDs as octet arrays, then the value).
template <typename V>
std::vector<uint8_t> payload(const std::vector<std::array<uint8_t, 16>>& guids, V value,
                             eprosima::fastcdr::Cdr::Endianness e) {
  std::vector<char> buf(256);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, e, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  for (const auto& g : guids) cdr.serializeArray(g.data(), g.size());
  cdr << value;
  return std::vector<uint8_t>(buf.begin(), buf.begin() + static_cast<long>(cdr.getSerializedDataLength()));
}

}  // namespace

TEST(StatsSamples, DecodesEveryLayoutInBothByteOrders) {
  for (auto e : {eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::BIG_ENDIANNESS}) {
    const auto w = guid(1), r = guid(100);
    auto lat = decodeStatsSample(StatsKind::kHistoryLatency, payload({w, r}, 123456.5f, e));
    ASSERT_TRUE(lat);
    EXPECT_EQ(lat->guid, guidFromBytes(w.data()));
    EXPECT_EQ(lat->reader_guid, guidFromBytes(r.data()));
    EXPECT_FLOAT_EQ(lat->value, 123456.5f);
    auto thr = decodeStatsSample(StatsKind::kPublicationThroughput, payload({w}, 5511.25f, e));
    ASSERT_TRUE(thr);
    EXPECT_FLOAT_EQ(thr->value, 5511.25f);
    auto cnt = decodeStatsSample(StatsKind::kDataCount, payload({w}, static_cast<uint64_t>(1234567890123ull), e));
    ASSERT_TRUE(cnt);
    EXPECT_EQ(cnt->value, 1234567890123.0);
    EXPECT_EQ(cnt->guid, guidFromBytes(w.data()));
  }
  EXPECT_EQ(guidFromBytes(guid(1).data()), "01.08.0f.16.1d.24.2b.32.39.40.47.4e|55.5c.63.6a");
}

TEST(StatsSamples, RejectsShortOrForeignPayloads) {
  const auto p = payload({guid(1)}, 1.0f, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  EXPECT_FALSE(decodeStatsSample(StatsKind::kHistoryLatency, p));  // 20 bytes of data, latency needs 36
  std::vector<uint8_t> pl_cdr = p;
  pl_cdr[1] = 3;  // PL_CDR_LE: not the plain CDR these types use
  EXPECT_FALSE(decodeStatsSample(StatsKind::kPublicationThroughput, pl_cdr));
  EXPECT_FALSE(decodeStatsSample(StatsKind::kDataCount, {0, 1, 0}));
}

TEST(StatsSamples, PerTopicRatesFromCumulativeCounts) {
  StatsAggregator a;
  const std::string w1 = guidFromBytes(guid(1).data()), w2 = guidFromBytes(guid(2).data()),
                    rd = guidFromBytes(guid(3).data());
  // Two writers of one topic: 50 and 25 DATA/s, reports out of order.
  a.add(StatsKind::kDataCount, {w1, "", 600}, 12.0);
  a.add(StatsKind::kDataCount, {w1, "", 100}, 2.0);
  a.add(StatsKind::kDataCount, {w1, "", 350}, 7.0);
  a.add(StatsKind::kDataCount, {w2, "", 10}, 0.0);
  a.add(StatsKind::kDataCount, {w2, "", 110}, 4.0);
  a.add(StatsKind::kPublicationThroughput, {w1, "", 5000}, 3.0);
  a.add(StatsKind::kPublicationThroughput, {w1, "", 4.8e6}, 6.0);  // a burst after a stall: the median ignores it
  a.add(StatsKind::kPublicationThroughput, {w1, "", 5600}, 9.0);
  a.add(StatsKind::kSubscriptionThroughput, {rd, "", 4000}, 9.0);
  a.add(StatsKind::kHistoryLatency, {w1, rd, 200e3}, 5.0);
  a.add(StatsKind::kHistoryLatency, {w2, rd, 400e3}, 6.0);
  a.add(StatsKind::kResentDatas, {w1, "", 3}, 1.0);
  a.add(StatsKind::kResentDatas, {w1, "", 8}, 11.0);
  const auto t = a.perTopic({{w1, "t"}, {w2, "t"}, {rd, "t"}});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].topic, "t");
  EXPECT_EQ(t[0].writers, 2u);
  EXPECT_EQ(t[0].readers, 1u);
  ASSERT_TRUE(t[0].samples_per_s);
  EXPECT_DOUBLE_EQ(*t[0].samples_per_s, 75.0);
  EXPECT_DOUBLE_EQ(t[0].publication_bytes_per_s, 5600);
  EXPECT_DOUBLE_EQ(t[0].subscription_bytes_per_s, 4000);
  EXPECT_DOUBLE_EQ(t[0].latency_mean_us, 300.0);
  EXPECT_DOUBLE_EQ(t[0].latency_max_us, 400.0);
  EXPECT_EQ(t[0].resent, 5u);
  // An entity discovery never named is reported, under "?".
  StatsAggregator b;
  b.add(StatsKind::kPublicationThroughput, {w1, "", 1}, 0);
  EXPECT_EQ(b.perTopic({})[0].topic, "?");
}
