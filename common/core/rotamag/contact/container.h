#pragma once
// The container the devices move in (the vial or tank of the plant's workspace): an axis-aligned box whose six
// faces are walls. A device's contact hull touching a face rests on it (rotamag/contact/contact_solver.h) instead of
// passing through; the bottom face is also the floor rolling devices roll on.
#include <array>

#include "rotamag/util/types.h"

namespace rotamag::contact {

// A wall plane: free space is normal . (x - point) >= 0.
struct WallPlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit, into the free space
};

struct Container {
  Vec3 min = Vec3::Zero();  // [m], world
  Vec3 max = Vec3::Zero();  // [m], world; max > min on every axis

  // Faces in the order -x, +x, -y, +y, -z (the floor), +z (the fluid's surface, a wall too).
  std::array<WallPlane, 6> walls() const;
  static constexpr int kFloor = 4;
  bool contains(const Vec3& p, double margin = 0.0) const;
};

}  // namespace rotamag::contact
