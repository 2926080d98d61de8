#pragma once
// Conversions between the core's Eigen vectors and the wire's rotamag::msg::Vector3 (idl/common.idl),
// shared by every DDS adapter.
#include "rotamag/msg/common.h"
#include "rotamag/util/types.h"

namespace rotamag::dds {

inline msg::Vector3 toMsg(const Vec3& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

// In place, for samples kept and refilled by a publishing loop.
inline void toMsg(const Vec3& v, msg::Vector3& out) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}

inline Vec3 fromMsg(const msg::Vector3& m) { return Vec3(m.x(), m.y(), m.z()); }

}  // namespace rotamag::dds
