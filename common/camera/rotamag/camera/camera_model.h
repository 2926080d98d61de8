#pragma once
// Pinhole camera with OpenCV conventions: intrinsics K, distortion (k1 k2 p1 p2 k3), extrinsics camera_R_world /
// camera_t_world (x_cam = R x_world + t), image size. A const model: every method is const and thread-safe.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rotamag::camera {

struct CameraModel {
  std::string camera_id = "camera0";
  int width = 640;
  int height = 480;
  cv::Matx33d K = cv::Matx33d::eye();       // [px]
  cv::Vec<double, 5> distortion{};          // k1 k2 p1 p2 k3
  cv::Matx33d R = cv::Matx33d::eye();       // camera_R_world
  cv::Vec3d t{0, 0, 0};                     // camera_t_world [m]

  // Throws ConfigError if K, the size, R (orthonormal, det +1) or the numbers are unusable.
  void validate() const;

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  cv::Vec3d rvec() const;                   // Rodrigues of R, for cv::projectPoints
  Eigen::Vector3d centre() const;           // camera centre in the world, -R^T t [m]
  Eigen::Vector3d toCamera(const Eigen::Vector3d& p_world) const;
  Eigen::Matrix3d rotation() const;         // R as Eigen
  // Unit world direction of the ray through an undistorted normalised image point (x, y) (z_cam = 1).
  Eigen::Vector3d rayWorld(const cv::Point2d& normalised) const;

  // World points -> distorted pixels (cv::projectPoints). `px` is resized to points.size().
  void project(const std::vector<cv::Point3d>& world, std::vector<cv::Point2d>& px) const;
  cv::Point2d project(const Eigen::Vector3d& p_world) const;
  // d(pixel)/d(world position) of the undistorted pinhole projection at p [px/m] (distortion is a small
  // correction of this at the lenses used here).
  Eigen::Matrix<double, 2, 3> projectionJacobian(const Eigen::Vector3d& p_world) const;
  // Distorted pixels -> undistorted normalised coordinates (cv::undistortPoints).
  void undistort(const std::vector<cv::Point2d>& px, std::vector<cv::Point2d>& normalised) const;
  // [R | t]: the projection matrix in normalised coordinates (for cv::triangulatePoints on undistorted points).
  cv::Matx34d normalisedProjection() const;
};

// A camera looking from `eye` at `target` with image "down" as close as possible to world `down`; focal length
// fx = fy = f [px], principal point at the image centre.
CameraModel lookAtCamera(const std::string& id, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& down, double f, int width, int height);

}  // namespace rotamag::camera
