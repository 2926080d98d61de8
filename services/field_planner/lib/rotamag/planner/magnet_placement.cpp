#include "rotamag/planner/magnet_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"

namespace rotamag {

bool withinReach(const Vec3& p, const PlacementLimits& l) {
  return (p.array() >= l.box_min.array()).all() && (p.array() <= l.box_max.array()).all();
}

MagnetAim aimFreeAxis(const Vec3& magnet_position, const Vec3& device_position, const Vec3& field_axis) {
  MagnetAim a;
  a.magnet_position = magnet_position;
  const Vec3 p = device_position - magnet_position;
  if (!(p.norm() > 1e-9) || !(field_axis.norm() > 0)) {
    a.reason = "device at the magnet's centre or no field axis";
    return a;
  }
  a.actuator_axis = magnet::actuatorAxisFromFieldAxis(field_axis.normalized(), p);  // ch.4 eq 5
  a.ok = a.actuator_axis.allFinite();
  if (!a.ok) a.reason = "eq 5 gave no axis";
  return a;
}

Vec3 meanForceOverRevolution(const Vec3& p, const Vec3& w_a, double m_a, double m_d, int samples) {
  const Vec3 w = w_a.normalized();
  const Vec3 u = w.unitOrthogonal();
  const Vec3 v = w.cross(u);
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < samples; ++k) {
    const double th = 2.0 * kPi * k / samples;
    const Vec3 ma = m_a * (std::cos(th) * u + std::sin(th) * v);
    const Vec3 h = magnet::dipoleFieldH(ma, p);
    if (!(h.norm() > 0)) continue;
    sum += magnet::dipoleForce(ma, m_d * h.normalized(), p);  // ch.4 eq 21, device moment along h
  }
  return sum / samples;
}

bool occludesSightline(const Vec3& magnet, const Vec3& device, const Vec3& camera, double clearance) {
  const Vec3 d = camera - device;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((magnet - device).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (magnet - (device + s * d)).norm() < clearance;
}

MagnetAim aimFixedAxis(const Vec3& device_position, const Vec3& field_axis, const Vec3& actuator_axis,
                       double distance, const PlacementLimits& limits, double m_a, double m_d,
                       const Vec3& preferred_direction, const Vec3* previous, double keep_within) {
  MagnetAim best;
  if (!(field_axis.norm() > 0) || !(actuator_axis.norm() > 0) || !(distance > 0)) {
    best.reason = "fixed axis needs a field axis, an actuator axis and a distance > 0";
    return best;
  }
  const Vec3 w_h = field_axis.normalized();
  const Vec3 dir = preferred_direction.norm() > 0 ? Vec3(preferred_direction.normalized()) : Vec3::Zero();
  const auto sols = magnet::solvePositionsReversible(w_h, actuator_axis.normalized(), distance, 1e-9);
  int below = 0, blocked = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec3& p, const Vec3& w_a, magnet::PositionKind kind) {
    ++best.candidates;
    const Vec3 magnet_pos = device_position - p;
    if (!withinReach(magnet_pos, limits)) {
      ++below;
      return;
    }
    for (const Vec3& c : limits.cameras) {
      if (occludesSightline(magnet_pos, device_position, c, limits.sightline_clearance)) {
        ++blocked;
        return;
      }
    }
    ++best.feasible;
    const Vec3 f = meanForceOverRevolution(p, w_a, m_a, m_d);
    const double force_score = dir.isZero() ? -f.norm() : f.dot(dir);
    // The branch the magnet is on outranks every other (continuity); among equals the force decides.
    const bool same_branch = previous && (magnet_pos - *previous).norm() <= keep_within;
    const double score = force_score + (same_branch ? 1e6 : 0.0);
    if (score > best_score) {
      best_score = score;
      best.ok = true;
      best.magnet_position = magnet_pos;
      best.actuator_axis = w_a;
      best.kind = kind;
      best.force_score = force_score;
    }
  };
  for (const auto& s : sols) {
    if (s.kind == magnet::PositionKind::kRadial) {
      // Every direction in the plane normal to w_a: sample it (5 degree steps).
      const Vec3 u = s.plane_normal.unitOrthogonal();
      const Vec3 v = s.plane_normal.cross(u);
      for (int k = 0; k < 72; ++k) {
        const double th = 2.0 * kPi * k / 72;
        consider(distance * (std::cos(th) * u + std::sin(th) * v), s.actuator_axis, s.kind);
      }
    } else {
      for (int i = 0; i < s.count; ++i) consider(s.positions[i], s.actuator_axis, s.kind);
    }
  }
  best.reason = std::to_string(best.candidates) + " candidates, " + std::to_string(below) + " out of reach, " +
                std::to_string(blocked) + " on a line of sight";
  if (!best.ok) best.reason = "no feasible magnet position: " + best.reason;
  return best;
}

}  // namespace rotamag
