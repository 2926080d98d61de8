// SequenceGuard (rotamag/dds/sequence_guard.h, issue 12 "Bad input"): per writer GUID, a sample is fresh only if
// its header.seq is above every seq seen from that writer; 0, a duplicate and an out-of-order seq are refused and
// counted stale_seq:<topic> on the node's health; writers are independent; the map stays bounded. The storm test
// (tests/integration/storm_test.cpp) checks the same through the services.
#include <cstdint>
#include <string>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sequence_guard.h"

namespace rotamag::dds {
namespace {

using testing::uniqueService;
namespace fdds = eprosima::fastdds::dds;

fdds::SampleInfo fromWriter(uint32_t id) {
  fdds::SampleInfo info;
  eprosima::fastrtps::rtps::GUID_t guid;
  guid.guidPrefix.value[0] = 1;
  guid.entityId.value[0] = static_cast<uint8_t>(id & 0xff);
  guid.entityId.value[1] = static_cast<uint8_t>((id >> 8) & 0xff);
  guid.entityId.value[2] = static_cast<uint8_t>((id >> 16) & 0xff);
  info.sample_identity.writer_guid(guid);
  return info;
}

class SequenceGuardTest : public testing::DdsTest {};

TEST_F(SequenceGuardTest, RefusesZeroDuplicateAndOutOfOrderPerWriterAndCountsThem) {
  Node node(uniqueService("seq-guard"));
  SequenceGuard guard(node, "rotamag/test/commands");
  const auto a = fromWriter(1), b = fromWriter(2);
  EXPECT_FALSE(guard.fresh(a, 0));  // seq counts from 1: 0 was never written by Writer::write
  EXPECT_TRUE(guard.fresh(a, 5));   // a writer's first sample may start anywhere (a reader that joined late)
  EXPECT_FALSE(guard.fresh(a, 5));  // duplicate
  EXPECT_FALSE(guard.fresh(a, 3));  // out of order / replayed
  EXPECT_TRUE(guard.fresh(a, 6));
  EXPECT_TRUE(guard.fresh(a, 100));  // a gap (samples lost or not for this reader) is fine
  EXPECT_FALSE(guard.fresh(a, 99));
  EXPECT_TRUE(guard.fresh(b, 1));  // another writer: its own sequence
  EXPECT_TRUE(guard.fresh(b, 2));
  EXPECT_FALSE(guard.fresh(b, 1));
  EXPECT_EQ(node.counter("stale_seq:rotamag/test/commands"), 5u);
}

TEST_F(SequenceGuardTest, StaysBoundedUnderManyWritersAndKeepsJudgingTheNewest) {
  Node node(uniqueService("seq-guard-many"));
  SequenceGuard guard(node, "rotamag/test/many");
  for (uint32_t w = 1; w <= 5000; ++w) ASSERT_TRUE(guard.fresh(fromWriter(w), 10));
  // The newest writer is still remembered: one entry goes per new writer beyond the bound, not the lot.
  EXPECT_FALSE(guard.fresh(fromWriter(5000), 10));
  EXPECT_FALSE(guard.fresh(fromWriter(5000), 9));
  EXPECT_EQ(node.counter("stale_seq:rotamag/test/many"), 2u);
}

}  // namespace
}  // namespace rotamag::dds
