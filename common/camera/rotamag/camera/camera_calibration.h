#pragma once
// Intrinsic calibration from checkerboard images (Zhang's method as in OpenCV): cv::findChessboardCorners,
// cv::cornerSubPix, cv::calibrateCamera; the result is written as a calibration YAML (camera_rig.h) that the
// localization service reads. The extrinsics written are those of the first image's board: world = that board's
// frame (x, y in the board plane along its rows and columns, origin at the first inner corner, z into the
// board) -- place the board at the workspace reference for a usable world frame.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/camera/camera_model.h"

namespace rotamag::camera {

struct CalibrationResult {
  CameraModel camera;
  double rms = 0;                    // RMS reprojection error [px]
  int images_used = 0;
  std::vector<std::string> rejected; // images without a detected board
};

// Throws std::runtime_error if an image cannot be read, sizes differ, or fewer than 3 boards are found.
CalibrationResult calibrateCamera(const std::vector<std::string>& image_paths, cv::Size board_inner_corners,
                                  double square_size, const std::string& camera_id = "camera0");

// Runs calibrateCamera and writes `out_yaml`; returns the RMS reprojection error [px].
double calibrateCameraFromImages(const std::vector<std::string>& image_paths, cv::Size board_inner_corners,
                                 double square_size, const std::string& out_yaml);

// A synthetic view of a checkerboard (inner_corners + 1 squares per side, white margin of one square) seen by
// `camera` with the board at board_R (camera_R_board) and board_t (camera_t_board) [m]: every pixel is traced
// back through the lens (cv::undistortPoints) to the board plane and the board is sampled there
// (supersampled 4x4), then a mild blur and noise. For tests and for checking a calibration set-up.
cv::Mat renderCheckerboard(const CameraModel& camera, const cv::Matx33d& board_R, const cv::Vec3d& board_t,
                           cv::Size inner_corners, double square_size, double noise_sigma = 1.0,
                           unsigned seed = 1);

}  // namespace rotamag::camera
