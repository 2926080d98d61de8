#include "rotamag/vision/centroid_model.h"

#include <algorithm>
#include <cmath>

#include "rotamag/camera/silhouette_renderer.h"

namespace rotamag::vision {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kStep = 5.0 * kPi / 180.0;
constexpr int kRolls = 12;
constexpr int kFirstReliable = 2;  // below 10 deg the axis is foreshortened to a few pixels; s * sin(alpha) ~ 0
}  // namespace

CentroidModel CentroidModel::calibrate(const camera::DeviceGeometry& geometry, const camera::CameraModel& reference,
                                       const SegmentationSettings& segmentation, const camera::RenderSettings& render) {
  CentroidModel model;
  model.geometry_ = geometry;
  if (geometry.shape == camera::BodyShape::kSphere) {
    // Round from every side: no offset, no roll variance, one extent (2 r); no axis to invert it for.
    for (int k = 0; k < kAngles; ++k) model.length_[k] = 2 * geometry.body_radius + 1e-9 * k;
    return model;
  }
  const double distance = std::max(reference.centre().norm(), 20 * geometry.boundingRadius());
  // Viewing along +y from -distance, image down = -z: x_h = (sin a, cos a, 0) makes angle a with the ray.
  const camera::CameraModel cam = camera::lookAtCamera("centroid_model", {0, -distance, 0}, {0, 0, 0}, {0, 0, -1},
                                       0.5 * (reference.fx() + reference.fy()), reference.width, reference.height);
  camera::RenderSettings rs = render;
  rs.vignetting = 0;
  camera::SilhouetteRenderer renderer(cam, rs, geometry);
  renderer.setNoise(false);
  SegmentationSettings seg = segmentation;
  seg.min_area_px = 1;
  seg.max_area_px = 1e12;
  BlobDetector detector(cam, seg);
  const double scale = cam.fx() / distance;  // px per m at O_h

  cv::Mat frame;
  std::vector<camera::DevicePlacement> devices(1);
  devices[0].geometry = &geometry;
  const Eigen::Vector3d ray = Eigen::Vector3d::UnitY();
  for (int k = 0; k < kAngles; ++k) {
    const double a = k * kStep;
    const Eigen::Vector3d x(std::sin(a), std::cos(a), 0.0);
    const Eigen::Vector3d w = k > 0 ? Eigen::Vector3d(ray.cross(x).normalized()) : Eigen::Vector3d::UnitZ();
    double sum_s = 0, sum_t = 0, sum_len = 0, sum_a2 = 0, sum_a = 0, sum_t2 = 0;
    int used = 0;
    for (int r = 0; r < kRolls; ++r) {
      // world_R_helix = R(x_h -> x) * R_x(roll)
      const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), x) *
                                   Eigen::Quaterniond(Eigen::AngleAxisd(2 * kPi * r / kRolls, Eigen::Vector3d::UnitX()));
      devices[0].orientation = q;
      renderer.render(devices, frame);
      const auto& blobs = detector.detect(frame, {});
      if (blobs.empty()) continue;
      const Blob* best = &blobs[0];
      for (const auto& b : blobs)
        if (b.area > best->area) best = &b;
      const cv::Point2d o = cam.project(Eigen::Vector3d::Zero());
      const cv::Point2d wi = cam.project(w * 1e-3) - o;
      const cv::Point2d wu = wi / std::hypot(wi.x, wi.y);
      const cv::Point2d uu(wu.y, -wu.x);  // image direction of x_h is perpendicular to that of w
      const cv::Point2d xi = cam.project(x * 1e-3) - o;
      const cv::Point2d u = (xi.x * uu.x + xi.y * uu.y) >= 0 ? uu : -uu;
      const cv::Point2d dc = best->centroid - o;
      const double along = (dc.x * u.x + dc.y * u.y) / scale, across = (dc.x * wu.x + dc.y * wu.y) / scale;
      if (k >= kFirstReliable) sum_s += along / std::sin(a);
      sum_a += along;
      sum_a2 += along * along;
      sum_t += across;
      sum_t2 += across * across;
      sum_len += best->length_px / scale;
      ++used;
    }
    if (used == 0) continue;
    model.offset_[k] = sum_s / used;
    model.perp_[k] = sum_t / used;
    model.length_[k] = sum_len / used;
    model.along_var_[k] = std::max(0.0, sum_a2 / used - (sum_a / used) * (sum_a / used));
    model.perp_var_[k] = std::max(0.0, sum_t2 / used - (sum_t / used) * (sum_t / used));
  }
  for (int k = 0; k < kFirstReliable; ++k) model.offset_[k] = model.offset_[kFirstReliable];
  if (geometry.convex()) {
    // Symmetric end to end and about its axis: the rendered offsets are zero up to pixel noise; set them so.
    model.offset_.fill(0.0);
    model.perp_.fill(0.0);
  }
  // Viewed along the axis the chiral offset has no defined direction; it fades to zero there.
  model.perp_[0] = 0;
  // The extent must grow with alpha to be inverted; keep it monotonic.
  for (int k = 1; k < kAngles; ++k) model.length_[k] = std::max(model.length_[k], model.length_[k - 1] + 1e-9);
  return model;
}

double CentroidModel::lookup(const std::array<double, kAngles>& table, double cos_alpha) {
  const double a = std::acos(std::clamp(std::abs(cos_alpha), 0.0, 1.0));
  const double f = a / kStep;
  const int k = std::clamp(static_cast<int>(f), 0, kAngles - 2);
  const double w = std::clamp(f - k, 0.0, 1.0);
  return (1 - w) * table[k] + w * table[k + 1];
}

double CentroidModel::sinAlphaFromLength(double length_m) const {
  if (length_m <= length_[0]) return 0.0;
  if (length_m >= length_[kAngles - 1]) return 1.0;
  int k = 0;
  while (k + 2 < kAngles && length_[k + 1] < length_m) ++k;
  const double w = (length_m - length_[k]) / (length_[k + 1] - length_[k]);
  return std::sin((k + w) * kStep);
}

}  // namespace rotamag::vision
