// The container's walls.
#include "rotamag/contact/container.h"

namespace rotamag::contact {

std::array<WallPlane, 6> Container::walls() const {
  std::array<WallPlane, 6> w;
  for (int axis = 0; axis < 3; ++axis) {
    w[2 * axis].point = min;
    w[2 * axis].normal = Vec3::Unit(axis);
    w[2 * axis + 1].point = max;
    w[2 * axis + 1].normal = -Vec3::Unit(axis);
  }
  return w;
}

bool Container::contains(const Vec3& p, double margin) const {
  for (int axis = 0; axis < 3; ++axis)
    if (p[axis] < min[axis] + margin || p[axis] > max[axis] - margin) return false;
  return true;
}

}  // namespace rotamag::contact
