// Camera files: the shipped rig, calibration YAML round trip, validation errors, projection conventions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rotamag/config/coil_config.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/vision/localization_config.h"

using namespace rotamag::camera;
using namespace rotamag::vision;

TEST(VisionCameraFiles, ShippedRigMatchesDefaultAndGeometry) {
  const CameraRig rig = loadCameraRig(rotamag::configPath("cameras.yaml"));
  const CameraRig def = defaultCameraRig();
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(rig.frame_rate, 30.0);
  for (size_t i = 0; i < 2; ++i) {
    for (int k = 0; k < 9; ++k) {
      EXPECT_NEAR(rig.cameras[i].model.K.val[k], def.cameras[i].model.K.val[k], 1e-9);
      EXPECT_NEAR(rig.cameras[i].model.R.val[k], def.cameras[i].model.R.val[k], 1e-9);
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rig.cameras[i].model.t[k], def.cameras[i].model.t[k], 1e-12);
  }
  // camera0 looks along +y at the vial centre: the centre projects to the principal point, +x goes right,
  // +z goes up; 20 mm of workspace span ~640 px.
  const CameraModel& c0 = rig.cameras[0].model;
  const cv::Point2d o = c0.project(Eigen::Vector3d::Zero());
  EXPECT_NEAR(o.x, c0.K(0, 2), 1e-9);
  const cv::Point2d px = c0.project(Eigen::Vector3d(10e-3, 0, 0)), pz = c0.project(Eigen::Vector3d(0, 0, 5e-3));
  EXPECT_NEAR(px.x - o.x, 320, 2);
  EXPECT_LT(pz.y, o.y);
  EXPECT_NEAR(c0.centre().y(), -0.25, 1e-12);
  // camera1 looks along -x.
  EXPECT_NEAR(rig.cameras[1].model.centre().x(), 0.25, 1e-12);
  const LocalizationConfig cfg = loadLocalizationConfig(rotamag::configPath("localization.yaml"));
  ASSERT_FALSE(cfg.devices.empty());
  EXPECT_DOUBLE_EQ(cfg.devices[0].geometry.helix_radius, 420e-6);
  EXPECT_DOUBLE_EQ(cfg.devices[0].geometry.head_offset, -2.25e-3);
}

TEST(VisionCameraFiles, CalibrationRoundTripAndErrors) {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/camera_files";
  std::filesystem::create_directories(dir);
  CameraModel cam = defaultCameraRig().cameras[1].model;
  saveCameraCalibration(dir + "/camera1.yaml", cam, 0.21);
  const CameraModel back = loadCameraCalibration(dir + "/camera1.yaml");
  EXPECT_EQ(back.camera_id, "camera1");
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(back.R.val[k], cam.R.val[k], 1e-12);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(back.distortion[k], cam.distortion[k], 1e-12);
  // A point projects identically through cv::projectPoints and the written-out model.
  std::vector<cv::Point2d> px;
  back.project({cv::Point3d(1e-3, 4e-3, -3e-3)}, px);
  const cv::Point2d p2 = back.project(Eigen::Vector3d(1e-3, 4e-3, -3e-3));
  EXPECT_NEAR(px[0].x, p2.x, 1e-6);
  EXPECT_NEAR(px[0].y, p2.y, 1e-6);

  std::ofstream(dir + "/bad.yaml") << "camera_id: c\nwidth: 640\nheight: 480\ncamera_matrix: [1,0,0,0,1,0,0,0,1]\n"
                                      "distortion: [0,0,0,0,0]\nrotation: [1,0,0,0,1,0,0,0,2]\ntranslation: [0,0,0]\n";
  try {
    loadCameraCalibration(dir + "/bad.yaml");
    FAIL() << "expected ConfigError";
  } catch (const rotamag::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("orthonormal"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/typo.yaml") << "camera_id: c\nwidht: 640\n";
  EXPECT_THROW(loadCameraCalibration(dir + "/typo.yaml"), rotamag::ConfigError);
  EXPECT_THROW(loadCameraCalibration(dir + "/nope.yaml"), rotamag::ConfigError);
}
