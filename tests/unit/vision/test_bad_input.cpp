// Bad frames are counted and reported, never crash the pipeline, and the next good frame is processed.
#include <gtest/gtest.h>

#include <vector>

#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

TEST(VisionBadInput, WrongSizeEncodingTruncatedAreCountedAndSkipped) {
  Scene scene;
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, LocalizerSettings{}, scene.rig.render);
  DevicePlacement d;
  d.position = {1e-3, -1e-3, 0.5e-3};
  d.orientation = test::orientationAlong({1, 0.2, 0.3});
  int64_t stamp = 1'000'000'000;
  auto good = [&]() {
    const auto& f = scene.render({d});
    std::vector<FrameInput> in(2);
    for (int c = 0; c < 2; ++c) in[c] = {f[c].data, f[c].total(), 640, 480, "mono8", true};
    return in;
  };
  for (int k = 0; k < 4; ++k, stamp += 33'333'333) loc.process(stamp, good());
  ASSERT_EQ(loc.poses().size(), 1u);
  const uint32_t track = loc.poses()[0].track_id;

  std::vector<uint8_t> small(320 * 240, 200), truncated(640 * 100, 200);
  auto in = good();
  in[1] = {small.data(), small.size(), 320, 240, "mono8", true};
  loc.process(stamp += 33'333'333, in);
  EXPECT_EQ(loc.counters().bad_frames_size, 1u);
  ASSERT_EQ(loc.issues().size(), 1u);
  EXPECT_NE(loc.issues()[0].find("camera1: wrong size 320x240"), std::string::npos) << loc.issues()[0];

  in = good();
  in[0].encoding = "rgb8";
  loc.process(stamp += 33'333'333, in);
  EXPECT_EQ(loc.counters().bad_frames_encoding, 1u);

  in = good();
  in[0] = {truncated.data(), truncated.size(), 640, 480, "mono8", true};
  in[1] = {nullptr, 0, 640, 480, "mono8", true};
  loc.process(stamp += 33'333'333, in);
  EXPECT_EQ(loc.counters().bad_frames_corrupt, 2u);
  EXPECT_EQ(loc.issues().size(), 2u);

  // The next good set is processed and the track survived the bad frames.
  const auto& poses = loc.process(stamp += 33'333'333, good());
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_TRUE(poses[0].measured);
  EXPECT_EQ(poses[0].track_id, track);
  EXPECT_LT((poses[0].position - d.position).norm(), 100e-6);
  EXPECT_TRUE(loc.issues().empty());
}

TEST(VisionBadInput, OneCameraMissingCoastsWithoutCrash) {
  Scene scene;
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, LocalizerSettings{}, scene.rig.render);
  DevicePlacement d;
  int64_t stamp = 1'000'000'000;
  for (int k = 0; k < 4; ++k, stamp += 33'333'333) loc.process(stamp, scene.render({d}));
  std::vector<cv::Mat> only_one = scene.render({d});
  only_one[1] = cv::Mat();
  const auto& poses = loc.process(stamp, only_one);
  EXPECT_EQ(loc.counters().missing_frames, 1u);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_FALSE(poses[0].measured);
}
