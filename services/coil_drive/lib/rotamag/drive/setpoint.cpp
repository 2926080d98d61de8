#include "rotamag/drive/setpoint.h"

#include <cmath>
#include <sstream>

namespace rotamag::drive {
namespace {

std::string vecText(const Vec3& v) {
  std::ostringstream os;
  os << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return os.str();
}

std::string numText(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string validateSetpoint(const FieldSetpoint& sp, const SetpointLimits& limits) {
  if (sp.device_id.size() > kMaxDeviceIdLength)
    return "device_id longer than " + std::to_string(kMaxDeviceIdLength) + " characters";
  if (!sp.axis.allFinite()) return "axis not finite: " + vecText(sp.axis);
  const double n = sp.axis.norm();
  if (!(std::abs(n - 1.0) <= kAxisNormTolerance))
    return "axis not a unit vector (|axis| = " + numText(n) + ", allowed 1 +- " + numText(kAxisNormTolerance) + ")";
  if (!std::isfinite(sp.angular_velocity)) return "angular_velocity not finite: " + numText(sp.angular_velocity);
  // Signed: (axis, -Omega) is the field of (-axis, Omega); the bound is on the rotation speed |Omega|.
  if (std::abs(sp.angular_velocity) > limits.max_omega)
    return "|angular_velocity| " + numText(std::abs(sp.angular_velocity)) + " rad/s above max_omega " +
           numText(limits.max_omega);
  if (!std::isfinite(sp.magnitude)) return "magnitude not finite: " + numText(sp.magnitude);
  if (sp.magnitude < 0) return "magnitude negative: " + numText(sp.magnitude) + " T";
  if (sp.magnitude > limits.max_field)
    return "magnitude " + numText(sp.magnitude) + " T above max_field " + numText(limits.max_field) + " T";
  if (!sp.phase_reference.allFinite()) return "phase_reference not finite: " + vecText(sp.phase_reference);
  const double s = sp.phase_reference.cwiseAbs().maxCoeff();
  if (s > 0) {
    // Pre-scaled so huge references do not overflow the norm.
    const Vec3 p = sp.phase_reference / s;
    const Vec3 a = sp.axis / n;
    const Vec3 in_plane = p - p.dot(a) * a;
    if (in_plane.norm() < 1e-6 * p.norm()) return "phase_reference parallel to the axis: " + vecText(sp.phase_reference);
  }
  return {};
}

}  // namespace rotamag::drive
