// The DDS message helpers the plant simulator and the service use (no participant is created): the common camera
// ones (rotamag/dds/camera_messages.h) and the localizer's.
#include <gtest/gtest.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/dds/camera_messages.h"
#include "rotamag/vision/localizer_messages.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::dds::fromCalibrationMsg;
using rotamag::dds::prepareFrameMsg;
using rotamag::dds::renderFrame;
using rotamag::dds::toCalibrationMsg;

TEST(VisionCameraMessages, CalibrationRoundTripAndRenderedFrameMessagesLocalize) {
  test::Scene scene;
  const CameraModel c1 = scene.rig.cameras[1].model;
  const CameraModel back = fromCalibrationMsg(toCalibrationMsg(c1));
  for (int k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(back.R.val[k], c1.R.val[k]);
  EXPECT_EQ(back.camera_id, "camera1");
  rotamag::msg::CameraCalibration bad = toCalibrationMsg(c1);
  bad.camera_matrix()[0] = -1;
  EXPECT_THROW(fromCalibrationMsg(bad), rotamag::ConfigError);

  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, LocalizerSettings{}, scene.rig.render);
  std::vector<rotamag::msg::CameraFrame> frames(2);
  for (int c = 0; c < 2; ++c) prepareFrameMsg(scene.rig.cameras[c].model, frames[c]);
  DevicePlacement d;
  d.position = {1e-3, 2e-3, -1e-3};
  d.orientation = test::orientationAlong({1, 1, 0.5});
  std::vector<FrameInput> in(2);
  for (int k = 0; k < 4; ++k) {
    const int64_t stamp = 1'000'000'000 + k * 33'333'333LL;
    for (int c = 0; c < 2; ++c) {
      renderFrame(scene.renderers[c], {d}, stamp, 2e-3, frames[c]);
      EXPECT_EQ(frames[c].header().stamp_ns(), stamp);
      EXPECT_EQ(frames[c].encoding().to_string(), "mono8");
      in[c] = frameInput(frames[c]);
    }
    loc.process(stamp, in);
  }
  ASSERT_EQ(loc.poses().size(), 1u);
  rotamag::msg::DevicePose pose;
  toPoseMsg(loc.poses()[0], 1.5e-3, pose);
  EXPECT_EQ(pose.device_id().to_string(), "swimmer1");
  EXPECT_EQ(pose.frame_stamp_ns(), 1'000'000'000 + 3 * 33'333'333LL);
  EXPECT_NEAR(pose.position().x(), d.position.x(), 100e-6);
  EXPECT_NEAR(pose.position().z(), d.position.z(), 100e-6);
  EXPECT_GT(pose.position_covariance()[0], 0.0);
  EXPECT_TRUE(pose.axis_valid());
  EXPECT_DOUBLE_EQ(pose.processing_latency(), 1.5e-3);
}
