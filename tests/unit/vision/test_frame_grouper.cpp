// Grouping frames of two cameras by exposure stamp.
#include <gtest/gtest.h>

#include "rotamag/vision/frame_grouper.h"

using namespace rotamag::camera;
using namespace rotamag::vision;

TEST(VisionFrameGrouper, CompletesByStampAndTimesOut) {
  FrameGrouper g(2, 100'000'000);
  std::vector<uint8_t> a(16, 1), b(16, 2);
  FrameSet out;
  EXPECT_TRUE(g.add(0, 1000, 4, 4, "mono8", a.data(), a.size(), 10));
  EXPECT_FALSE(g.take(out, 20, 0));  // camera1 missing, not timed out
  EXPECT_TRUE(g.add(1, 2000, 4, 4, "mono8", b.data(), b.size(), 30));  // another instant
  EXPECT_TRUE(g.add(1, 1000, 4, 4, "mono8", b.data(), b.size(), 40));
  ASSERT_TRUE(g.take(out, 50, 0));
  EXPECT_EQ(out.stamp_ns, 1000);
  EXPECT_EQ(out.count, 2);
  EXPECT_EQ(out.slots[1].data[0], 2);
  EXPECT_EQ(out.slots[0].input().size, 16u);
  // Stamp 2000 has only camera1: ready after the timeout, with what it has.
  EXPECT_FALSE(g.take(out, 60, 0));
  ASSERT_TRUE(g.take(out, 30 + 100'000'000, 0));
  EXPECT_EQ(out.stamp_ns, 2000);
  EXPECT_FALSE(out.slots[0].present);
  // A frame of an instant already processed is late.
  EXPECT_FALSE(g.add(0, 1500, 4, 4, "mono8", a.data(), a.size(), 70));
  EXPECT_EQ(g.lateFrames(), 1u);
}
