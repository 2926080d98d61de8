#pragma once
// The lumen of seed ch.4 sec.III: a clear PVC tube of 22.2 mm inner diameter the devices were driven through
// (straight for fig.6 and 7, curved for fig.8). Pure geometry: a centreline (a polyline or a circular arc) and a bore
// radius; the closest centreline point, its tangent, and the distance to the wall. The centreline is continued
// straight beyond both ends along the end tangents (a device driven past an end stays in a straight tube, it does not
// fall out), so closest() is defined everywhere. Devices use it for their contact (threaded_capsule, rolling_sphere).
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag::device {

// Where a point is relative to the lumen.
struct LumenPoint {
  double s = 0.0;                    // arc length of the closest centreline point from the start [m] (< 0 or > length
                                     // on the straight continuations)
  Vec3 centre = Vec3::Zero();        // closest centreline point, world [m]
  Vec3 tangent = Vec3::UnitX();      // unit centreline tangent there (direction of increasing s)
  Vec3 offset = Vec3::Zero();        // point - centre [m] (normal to the tangent but beside a polyline kink)
  double distance = 0.0;             // |offset| [m]
  double wall_distance = 0.0;        // bore radius - distance: >= 0 inside the bore [m]
};

class Lumen {
 public:
  // A polyline centreline through >= 2 points (world [m]); no zero-length segment. Throws std::invalid_argument.
  static Lumen polyline(std::vector<Vec3> points, double bore_radius);
  // A circular arc: centre, radius, the unit normal of its plane (the arc turns right-handedly about it), the unit
  // direction from the centre to the start point (normal to `normal`), and the swept angle in (0, 2 pi).
  // Throws std::invalid_argument (also when radius <= bore_radius: the tube would overlap itself).
  static Lumen arc(const Vec3& centre, double radius, const Vec3& normal, const Vec3& start_direction, double sweep,
                   double bore_radius);

  double boreRadius() const { return bore_radius_; }
  double length() const { return length_; }
  bool isArc() const { return is_arc_; }
  // Centreline point and unit tangent at arc length s (the straight continuations outside [0, length]).
  Vec3 pointAt(double s) const;
  Vec3 tangentAt(double s) const;
  // The closest centreline point to x. No allocation.
  LumenPoint closest(const Vec3& x) const;
  // Bore radius minus the distance of x from the centreline (>= 0 inside the bore).
  double wallDistance(const Vec3& x) const { return closest(x).wall_distance; }

  const std::vector<Vec3>& points() const { return points_; }  // polyline vertices (empty for an arc)

 private:
  Lumen() = default;
  void finish(LumenPoint& r, const Vec3& x) const;

  double bore_radius_ = 0.0;
  double length_ = 0.0;
  bool is_arc_ = false;
  // polyline
  std::vector<Vec3> points_;
  std::vector<double> s_at_;  // arc length at each vertex
  // arc: x(phi) = c + rho (cos phi u + sin phi w), w = n x u, phi in [0, sweep], s = rho phi
  Vec3 c_ = Vec3::Zero(), n_ = Vec3::UnitZ(), u_ = Vec3::UnitX(), w_ = Vec3::UnitY();
  double rho_ = 0.0, sweep_ = 0.0;
};

}  // namespace rotamag::device
