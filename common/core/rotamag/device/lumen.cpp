// The lumen's centreline geometry (seed ch.4 sec.III: 22.2 mm bore; straight and curved, fig.6-8).
#include "rotamag/device/lumen.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rotamag::device {
namespace {

void requireBore(double bore_radius) {
  if (!(bore_radius > 0) || !std::isfinite(bore_radius))
    throw std::invalid_argument("lumen: bore radius must be > 0");
}

// Closest point to x on the segment a + t d (|d| = 1), t in [lo, hi] (lo/hi may be infinite).
double closestOnLine(const Vec3& a, const Vec3& d, double lo, double hi, const Vec3& x) {
  const double t = (x - a).dot(d);
  return t < lo ? lo : (t > hi ? hi : t);
}

}  // namespace

Lumen Lumen::polyline(std::vector<Vec3> points, double bore_radius) {
  requireBore(bore_radius);
  if (points.size() < 2) throw std::invalid_argument("lumen: polyline needs at least 2 points");
  Lumen l;
  l.bore_radius_ = bore_radius;
  l.s_at_.assign(points.size(), 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw std::invalid_argument("lumen: polyline point " + std::to_string(i) + " is not finite");
    if (i == 0) continue;
    const double len = (points[i] - points[i - 1]).norm();
    if (!(len > 1e-9))
      throw std::invalid_argument("lumen: polyline points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " coincide (zero-length segment)");
    l.s_at_[i] = l.s_at_[i - 1] + len;
  }
  l.length_ = l.s_at_.back();
  l.points_ = std::move(points);
  return l;
}

Lumen Lumen::arc(const Vec3& centre, double radius, const Vec3& normal, const Vec3& start_direction, double sweep,
                 double bore_radius) {
  requireBore(bore_radius);
  if (!centre.allFinite()) throw std::invalid_argument("lumen: arc centre must be finite");
  if (!(radius > bore_radius) || !std::isfinite(radius))
    throw std::invalid_argument("lumen: arc radius must be larger than the bore radius");
  if (!(normal.allFinite() && normal.norm() > 1e-12)) throw std::invalid_argument("lumen: arc normal must be non-zero");
  if (!(start_direction.allFinite() && start_direction.norm() > 1e-12))
    throw std::invalid_argument("lumen: arc start_direction must be non-zero");
  const Vec3 n = normal.normalized(), u = start_direction.normalized();
  if (std::abs(n.dot(u)) > 1e-6) throw std::invalid_argument("lumen: arc start_direction must be normal to its normal");
  if (!(sweep > 0 && sweep < 2.0 * kPi)) throw std::invalid_argument("lumen: arc sweep must be in (0, 2 pi)");
  Lumen l;
  l.bore_radius_ = bore_radius;
  l.is_arc_ = true;
  l.c_ = centre;
  l.n_ = n;
  l.u_ = (u - n.dot(u) * n).normalized();
  l.w_ = n.cross(l.u_);
  l.rho_ = radius;
  l.sweep_ = sweep;
  l.length_ = radius * sweep;
  return l;
}

Vec3 Lumen::pointAt(double s) const {
  if (is_arc_) {
    if (s < 0.0) return pointAt(0.0) + s * tangentAt(0.0);
    if (s > length_) return pointAt(length_) + (s - length_) * tangentAt(length_);
    const double phi = s / rho_;
    return c_ + rho_ * (std::cos(phi) * u_ + std::sin(phi) * w_);
  }
  if (s <= 0.0) return points_.front() + s * tangentAt(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    if (s <= s_at_[i] || i + 1 == points_.size())
      return points_[i - 1] + (s - s_at_[i - 1]) * (points_[i] - points_[i - 1]).normalized();
  return points_.back();
}

Vec3 Lumen::tangentAt(double s) const {
  if (is_arc_) {
    const double phi = (s < 0.0 ? 0.0 : (s > length_ ? length_ : s)) / rho_;
    return -std::sin(phi) * u_ + std::cos(phi) * w_;  // d/ds of pointAt
  }
  std::size_t i = 1;
  while (i + 1 < points_.size() && s > s_at_[i]) ++i;
  return (points_[i] - points_[i - 1]).normalized();
}

void Lumen::finish(LumenPoint& r, const Vec3& x) const {
  r.offset = x - r.centre;  // normal to the tangent, except beside a polyline's kink (closest point = the vertex)
  r.distance = r.offset.norm();
  r.wall_distance = bore_radius_ - r.distance;
}

LumenPoint Lumen::closest(const Vec3& x) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LumenPoint best;
  double best_d2 = kInf;
  auto consider = [&](double s, const Vec3& c, const Vec3& t) {
    const double d2 = (x - c).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = s;
      best.centre = c;
      best.tangent = t;
    }
  };
  if (is_arc_) {
    // The arc itself: the projection's angle, if it falls within the sweep.
    const Vec3 q = x - c_ - (x - c_).dot(n_) * n_;
    double phi = std::atan2(q.dot(w_), q.dot(u_));
    if (phi < 0.0) phi += 2.0 * kPi;
    if (phi <= sweep_) consider(rho_ * phi, c_ + rho_ * (std::cos(phi) * u_ + std::sin(phi) * w_),
                                -std::sin(phi) * u_ + std::cos(phi) * w_);
    // The straight continuations beyond both ends.
    const Vec3 a0 = pointAt(0.0), t0 = tangentAt(0.0);
    const double s0 = closestOnLine(a0, t0, -kInf, 0.0, x);
    consider(s0, a0 + s0 * t0, t0);
    const Vec3 a1 = pointAt(length_), t1 = tangentAt(length_);
    const double s1 = closestOnLine(a1, t1, 0.0, kInf, x);
    consider(length_ + s1, a1 + s1 * t1, t1);
  } else {
    const std::size_t last = points_.size() - 1;
    for (std::size_t i = 1; i <= last; ++i) {
      const Vec3& a = points_[i - 1];
      const double len = s_at_[i] - s_at_[i - 1];
      const Vec3 d = (points_[i] - a) / len;
      const double t = closestOnLine(a, d, i == 1 ? -kInf : 0.0, i == last ? kInf : len, x);
      consider(s_at_[i - 1] + t, a + t * d, d);
    }
  }
  finish(best, x);
  return best;
}

}  // namespace rotamag::device
