#pragma once
// A rotating-field setpoint as the drive sees it (DDS-free mirror of idl/coil.idl RotatingFieldSetpoint) and
// its validation. Limits are enforced here, in the drive, whatever the planner did (ARCHITECTURE: bad input
// never reaches an amplifier).
#include <cstdint>
#include <string>
#include "rotamag/util/types.h"

namespace rotamag::drive {

struct FieldSetpoint {
  std::string device_id;               // informational, <= kMaxDeviceIdLength characters
  Vec3 axis = Vec3::UnitZ();           // unit rotation axis x~ (world)
  double angular_velocity = 0;         // Omega [rad/s], signed: (axis, -Omega) = (-axis, Omega)
  double magnitude = 0;                // |B| [T]
  Vec3 phase_reference = Vec3::Zero(); // zero = keep the current phase
  bool enable = true;                  // false = ramp to zero and hold
  int64_t source_frame_stamp_ns = 0;   // provenance only (closed loop: stamp of the camera frame behind it)
};

inline constexpr std::size_t kMaxDeviceIdLength = 32;  // idl: string<32>
inline constexpr double kAxisNormTolerance = 1e-3;     // | |axis| - 1 | allowed

struct SetpointLimits {
  double max_omega = 2 * kPi * 30;  // [rad/s]
  double max_field = 0.012;         // [T]
};

// Empty string if valid, else the reason (names the field and the offending value).
std::string validateSetpoint(const FieldSetpoint& sp, const SetpointLimits& limits);

}  // namespace rotamag::drive
