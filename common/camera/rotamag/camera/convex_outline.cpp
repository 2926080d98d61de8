#include "rotamag/camera/convex_outline.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

namespace rotamag::camera {

namespace {
constexpr double kPi = 3.14159265358979323846;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

ConvexOutline::ConvexOutline(int rim_points) : n_(std::max(8, rim_points)) {
  rim_.reserve(2 * n_);
  norm_.reserve(2 * n_);
}

void ConvexOutline::addCircle(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius_in) {
  const Eigen::Vector3d e1 = normal.unitOrthogonal();
  const Eigen::Vector3d e2 = normal.cross(e1);
  // The n-gon through points at radius r sqrt(2 pi / (n sin(2 pi / n))) has the circle's area (an inscribed one
  // falls short by (2 pi / n)^2 / 6: 4e-4 at n = 128).
  const double radius = radius_in * std::sqrt(2 * kPi / (n_ * std::sin(2 * kPi / n_)));
  for (int k = 0; k < n_; ++k) {
    const double a = 2 * kPi * k / n_;
    rim_.push_back(centre + radius * (std::cos(a) * e1 + std::sin(a) * e2));
  }
}

bool ConvexOutline::compute(const CameraModel& cam, const DeviceGeometry& g, const Eigen::Vector3d& position,
                            const Eigen::Vector3d& axis) {
  rim_.clear();
  px_.clear();
  const Eigen::Matrix3d r = cam.rotation();
  const Eigen::Vector3d p = cam.toCamera(position);     // camera frame: the camera centre is the origin
  const Eigen::Vector3d a = (r * axis).normalized();
  const double radius = g.body_radius;
  auto limb = [&](const Eigen::Vector3d& centre) {     // the grazing circle of a ball seen from the origin
    const double d = centre.norm();
    if (d <= radius) return false;
    const Eigen::Vector3d e = centre / d;
    addCircle(centre - (radius * radius / d) * e, e, radius * std::sqrt(1 - radius * radius / (d * d)));
    return true;
  };
  bool ok = true;
  if (g.shape == BodyShape::kSphere) {
    ok = limb(p);
  } else if (g.ends == CapsuleEnds::kHemispherical) {
    ok = limb(p + 0.5 * g.body_length * a) && limb(p - 0.5 * g.body_length * a);
  } else {
    addCircle(p + 0.5 * g.body_length * a, a, radius);
    addCircle(p - 0.5 * g.body_length * a, a, radius);
  }
  if (!ok) return false;
  norm_.clear();
  for (const auto& q : rim_) {
    if (q.z() <= 1e-6) return false;  // a part at or behind the camera plane: no finite image
    norm_.emplace_back(q.x() / q.z(), q.y() / q.z());
  }
  // Andrew's monotone chain on the undistorted images (straight lines there are straight in 3-D).
  std::vector<int> idx(norm_.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::sort(idx.begin(), idx.end(), [&](int i, int j) {
    return norm_[i].x() < norm_[j].x() || (norm_[i].x() == norm_[j].x() && norm_[i].y() < norm_[j].y());
  });
  hull_.assign(2 * idx.size(), 0);
  int k = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    while (k >= 2 && cross(norm_[hull_[k - 2]], norm_[hull_[k - 1]], norm_[idx[i]]) <= 0) --k;
    hull_[k++] = idx[i];
  }
  for (int i = static_cast<int>(idx.size()) - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(norm_[hull_[k - 2]], norm_[hull_[k - 1]], norm_[idx[i]]) <= 0) --k;
    hull_[k++] = idx[i];
  }
  hull_.resize(std::max(0, k - 1));
  // Each hull edge is a 3-D segment between two rim points: sample it so that distortion can bend it. Edges
  // between neighbours on one circle are short; the tangent edges of a capsule are long.
  const double f = 0.5 * (cam.fx() + cam.fy());
  dense_.clear();
  for (size_t i = 0; i < hull_.size(); ++i) {
    const int i0 = hull_[i], i1 = hull_[(i + 1) % hull_.size()];
    const double len_px = f * (norm_[i1] - norm_[i0]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len_px / 4.0)));
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector3d q = rim_[i0] + (rim_[i1] - rim_[i0]) * (static_cast<double>(s) / steps);
      dense_.emplace_back(q.x(), q.y(), q.z());
    }
  }
  cv::projectPoints(dense_, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K), cv::Mat(cam.distortion), px_);
  return !px_.empty();
}

double ConvexOutline::area() const {
  double s = 0;
  for (size_t i = 0; i < px_.size(); ++i) {
    const cv::Point2d& a = px_[i];
    const cv::Point2d& b = px_[(i + 1) % px_.size()];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * std::abs(s);
}

cv::Point2d ConvexOutline::centroid() const {
  // Shoelace: centroid of the polygon's area.
  double s = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < px_.size(); ++i) {
    const cv::Point2d& a = px_[i];
    const cv::Point2d& b = px_[(i + 1) % px_.size()];
    const double w = a.x * b.y - b.x * a.y;
    s += w;
    cx += (a.x + b.x) * w;
    cy += (a.y + b.y) * w;
  }
  if (std::abs(s) < 1e-12) return px_.empty() ? cv::Point2d() : px_[0];
  return {cx / (3 * s), cy / (3 * s)};
}

}  // namespace rotamag::camera
