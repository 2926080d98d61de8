#pragma once
// Where the actuator magnet goes and about which axis it spins, so that the field at the device rotates about a
// commanded axis w_h (seed ch.4 sec. II-A):
//   - free axis: the magnet's position is given (held relative to the device, or an open-loop trajectory), the
//     spin axis is solved from eq 5, w_a = unit(H(p̂) w_h), at every step from the localized device position;
//   - fixed axis: the spin axis is given (up to its sense), the position is chosen among the solutions of
//     eq 13 for both spin senses (fig.2: up to four), skipping those outside the arm's box (below the floor),
//     those on a camera's line of sight to the device (fig.8: "caused the actuator magnet ... to occlude the UMD"),
//     and preferring the one whose mean magnetic force helps the motion most (fig.6(c), sec. IV-B).
// p is always the device's position relative to the magnet's centre (ch.4 eq 3): magnet = device - p.
// Pure functions, no allocation beyond the reason strings.
#include <string>
#include <vector>

#include "rotamag/magnet/position_solutions.h"
#include "rotamag/util/types.h"

namespace rotamag {

struct PlacementLimits {
  Vec3 box_min = Vec3(-0.15, -0.15, 0.05);  // the magnet centre's reachable box (world) [m]; box_min.z = the floor
  Vec3 box_max = Vec3(0.15, 0.15, 0.30);
  std::vector<Vec3> cameras;                // camera centres (world) [m]: keep off their lines of sight
  double sightline_clearance = 0.025;       // [m] magnet radius + margin from a line of sight
};

// True when the magnet centre p is inside the arm's box.
bool withinReach(const Vec3& p, const PlacementLimits& limits);

struct MagnetAim {
  bool ok = false;
  Vec3 magnet_position = Vec3::Zero();      // world [m]
  Vec3 actuator_axis = Vec3::UnitX();       // unit: the magnet spins right-handed about it (positive rate)
  magnet::PositionKind kind = magnet::PositionKind::kGeneral;
  int candidates = 0;                       // fixed axis: solutions considered (both senses)
  int feasible = 0;                         // ... inside the box and off the lines of sight
  double force_score = 0;                   // fixed axis: the chosen candidate's mean useful force [N]
  std::string reason;                       // why not ok, or what was skipped
};

// Free axis (ch.4 eq 5). Fails (ok = false) only for a device at the magnet's centre or a zero field_axis.
MagnetAim aimFreeAxis(const Vec3& magnet_position, const Vec3& device_position, const Vec3& field_axis);

// Fixed axis (ch.4 eq 13, both senses of actuator_axis) at `distance` [m] from the device. m_a, m_d: moment
// magnitudes [A m^2] for the force score; preferred_direction: the device's desired motion (zero: prefer the
// weakest mean force). In the radial case (w_h = -w_a, every p ⟂ w_a works) the plane is sampled.
// previous: the magnet position chosen at the last step (nullptr: none). A feasible candidate within keep_within
// of it is kept (the same branch of solutions, moving continuously), so equal scores never make the magnet shuttle
// between branches; the force score decides only at the start or when the branch becomes infeasible.
MagnetAim aimFixedAxis(const Vec3& device_position, const Vec3& field_axis, const Vec3& actuator_axis,
                       double distance, const PlacementLimits& limits, double m_a, double m_d,
                       const Vec3& preferred_direction, const Vec3* previous = nullptr, double keep_within = 0.03);

// Mean magnetic force [N] on a synchronous device (moment m_d along the local field, the small-lag limit) over one
// revolution of a magnet of moment m_a spinning about w_a, device at p relative to the magnet (ch.4 eq 21).
Vec3 meanForceOverRevolution(const Vec3& p, const Vec3& w_a, double m_a, double m_d, int samples = 36);

// True when a magnet at `magnet` lies within `clearance` of the segment device -> camera.
bool occludesSightline(const Vec3& magnet, const Vec3& device, const Vec3& camera, double clearance);

}  // namespace rotamag
