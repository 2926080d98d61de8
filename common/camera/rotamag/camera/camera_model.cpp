#include "rotamag/camera/camera_model.h"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "rotamag/config/coil_config.h"

namespace rotamag::camera {

void CameraModel::validate() const {
  auto bad = [&](const std::string& why) { throw ConfigError("camera '" + camera_id + "': " + why); };
  if (camera_id.empty() || camera_id.size() > 31) bad("camera_id must have 1..31 characters");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) bad("image size out of range");
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(K.val[i]) || !std::isfinite(R.val[i])) bad("non-finite camera matrix or rotation");
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(distortion[i])) bad("non-finite distortion");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t[i])) bad("non-finite translation");
  if (K(0, 0) <= 0 || K(1, 1) <= 0) bad("focal lengths must be positive");
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1) bad("camera matrix must be [fx s cx; 0 fy cy; 0 0 1]");
  if (K(0, 2) < 0 || K(0, 2) > width || K(1, 2) < 0 || K(1, 2) > height) bad("principal point outside the image");
  const Eigen::Matrix3d r = rotation();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0)
    bad("rotation must be orthonormal with det +1");
}

Eigen::Matrix3d CameraModel::rotation() const {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = R(i, j);
  return r;
}

cv::Vec3d CameraModel::rvec() const {
  cv::Vec3d rv;
  cv::Rodrigues(R, rv);
  return rv;
}

Eigen::Vector3d CameraModel::centre() const { return -rotation().transpose() * Eigen::Vector3d(t[0], t[1], t[2]); }

Eigen::Vector3d CameraModel::toCamera(const Eigen::Vector3d& p) const {
  return rotation() * p + Eigen::Vector3d(t[0], t[1], t[2]);
}

Eigen::Vector3d CameraModel::rayWorld(const cv::Point2d& n) const {
  return (rotation().transpose() * Eigen::Vector3d(n.x, n.y, 1.0)).normalized();
}

void CameraModel::project(const std::vector<cv::Point3d>& world, std::vector<cv::Point2d>& px) const {
  px.resize(world.size());
  if (world.empty()) return;
  cv::projectPoints(world, rvec(), cv::Vec3d(t), cv::Mat(K), cv::Mat(distortion), px);
}

cv::Point2d CameraModel::project(const Eigen::Vector3d& p_world) const {
  // Same model as cv::projectPoints (OpenCV's 5-coefficient radial-tangential distortion), written out so
  // the per-track predictions in the hot path need no temporaries.
  const Eigen::Vector3d c = toCamera(p_world);
  const double x = c.x() / c.z(), y = c.y() / c.z();
  const double r2 = x * x + y * y;
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3], k3 = distortion[4];
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2)};
}

Eigen::Matrix<double, 2, 3> CameraModel::projectionJacobian(const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d c = toCamera(p_world);
  Eigen::Matrix<double, 2, 3> d;  // d(u, v)/d(camera coordinates)
  d << K(0, 0) / c.z(), K(0, 1) / c.z(), -(K(0, 0) * c.x() + K(0, 1) * c.y()) / (c.z() * c.z()),
      0.0, K(1, 1) / c.z(), -K(1, 1) * c.y() / (c.z() * c.z());
  return d * rotation();
}

void CameraModel::undistort(const std::vector<cv::Point2d>& px, std::vector<cv::Point2d>& normalised) const {
  normalised.resize(px.size());
  if (px.empty()) return;
  cv::undistortPoints(px, normalised, cv::Mat(K), cv::Mat(distortion));
}

cv::Matx34d CameraModel::normalisedProjection() const {
  cv::Matx34d p;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p(i, j) = R(i, j);
    p(i, 3) = t[i];
  }
  return p;
}

CameraModel lookAtCamera(const std::string& id, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& down, double f, int width, int height) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d y = down - down.dot(z) * z;
  if (y.norm() < 1e-9) throw ConfigError("camera '" + id + "': 'down' is parallel to the viewing direction");
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  CameraModel cam;
  cam.camera_id = id;
  cam.width = width;
  cam.height = height;
  cam.K = cv::Matx33d(f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  const Eigen::Vector3d tt = -r * eye;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam.R(i, j) = r(i, j);
    cam.t[i] = tt[i];
  }
  return cam;
}

}  // namespace rotamag::camera
