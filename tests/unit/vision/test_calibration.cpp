// Camera calibration from synthetic checkerboard views of known intrinsics and distortion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rotamag/camera/camera_calibration.h"
#include "rotamag/camera/camera_rig.h"

using namespace rotamag::camera;

TEST(VisionCalibration, RecoversIntrinsicsFromRenderedBoards) {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/calibration";
  std::filesystem::create_directories(dir);
  CameraModel truth;
  truth.camera_id = "camera0";
  truth.K = cv::Matx33d(820, 0, 330, 0, 815, 236, 0, 0, 1);
  truth.distortion = cv::Vec<double, 5>(-0.21, 0.08, 0.0012, -0.0008, 0.0);
  const cv::Size inner(9, 6);
  const double square = 0.01;
  // Board centre 0.45 m in front, tilted up to ~35 deg about different axes.
  const double tilts[][3] = {{0, 0, 0},      {0.5, 0, 0},  {-0.5, 0, 0}, {0, 0.55, 0},   {0, -0.55, 0},
                             {0.35, 0.35, 0.3}, {-0.4, 0.3, -0.2}, {0.3, -0.45, 0.5}, {-0.3, -0.3, 1.2},
                             {0.2, 0.5, -0.8}, {0.45, -0.2, 2.0}, {-0.2, 0.4, 0.1}};
  std::vector<std::string> paths;
  int i = 0;
  for (const auto& tl : tilts) {
    cv::Matx33d r;
    cv::Rodrigues(cv::Vec3d(tl[0], tl[1], tl[2]), r);
    const cv::Vec3d centre_board(4 * square, 2.5 * square, 0);  // middle of the inner corners
    const cv::Vec3d offset(0.02 * ((i % 3) - 1), 0.015 * ((i % 2) ? 1 : -1), 0.40 + 0.01 * (i % 4));
    const cv::Vec3d t = offset - r * centre_board;
    const cv::Mat img = renderCheckerboard(truth, r, t, inner, square, 1.5, 100 + i);
    paths.push_back(dir + "/board_" + std::to_string(i++) + ".png");
    ASSERT_TRUE(cv::imwrite(paths.back(), img));
  }
  const std::string out = dir + "/camera0.yaml";
  const double rms = calibrateCameraFromImages(paths, inner, square, out);
  const CameraModel cal = loadCameraCalibration(out);
  std::printf("calibration: rms %.3f px; fx %.2f (%.2f) fy %.2f (%.2f) cx %.2f (%.2f) cy %.2f (%.2f) k1 %.3f (%.3f)\n",
              rms, cal.K(0, 0), truth.K(0, 0), cal.K(1, 1), truth.K(1, 1), cal.K(0, 2), truth.K(0, 2), cal.K(1, 2),
              truth.K(1, 2), cal.distortion[0], truth.distortion[0]);
  EXPECT_LT(rms, 0.5);
  EXPECT_NEAR(cal.K(0, 0), truth.K(0, 0), 0.01 * truth.K(0, 0));
  EXPECT_NEAR(cal.K(1, 1), truth.K(1, 1), 0.01 * truth.K(1, 1));
  EXPECT_NEAR(cal.K(0, 2), truth.K(0, 2), 0.01 * truth.K(0, 2));
  EXPECT_NEAR(cal.K(1, 2), truth.K(1, 2), 0.01 * truth.K(1, 2));
  EXPECT_NEAR(cal.distortion[0], truth.distortion[0], 0.03);
  EXPECT_EQ(cal.camera_id, "camera0");
  EXPECT_EQ(cal.width, 640);
}

TEST(VisionCalibration, TooFewBoardsIsAnError) {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/calibration_blank";
  std::filesystem::create_directories(dir);
  std::vector<std::string> paths;
  for (int i = 0; i < 3; ++i) {
    paths.push_back(dir + "/blank_" + std::to_string(i) + ".png");
    cv::imwrite(paths.back(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)));
  }
  EXPECT_THROW(calibrateCameraFromImages(paths, {9, 6}, 0.01, dir + "/x.yaml"), std::runtime_error);
  EXPECT_THROW(calibrateCameraFromImages({dir + "/missing.png"}, {9, 6}, 0.01, dir + "/x.yaml"), std::runtime_error);
}
