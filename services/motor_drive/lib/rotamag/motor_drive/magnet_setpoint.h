#pragma once
// A magnet setpoint as the motor drive sees it: the DDS-free mirror of idl/magnet.idl MagnetSetpoint.
#include <cstdint>
#include <string>

#include "rotamag/util/types.h"

namespace rotamag::motor {

enum class SpeedLaw : uint8_t { kConstant = 0, kLateralForce = 1 };  // MagnetSetpoint.speed_law

struct MagnetSetpoint {
  std::string device_id;               // informational, <= 32 characters (idl string<32>)
  Vec3 position = Vec3::Zero();        // actuator magnet centre (world) [m]
  Vec3 rotation_axis = Vec3::UnitX();  // unit axis the dipole rotates about (world, ch.4)
  double angular_velocity = 0;         // signed spin rate about rotation_axis [rad/s]; for speed_law 1 the mean rate
  uint8_t speed_law = 0;               // SpeedLaw
  Vec3 device_position = Vec3::Zero(); // the device (world) [m]: the law's theta is measured toward it (ch.5 fig.2)
  bool device_position_valid = false;  // false: the configured speed_law.device_direction is used
  bool enable = true;                  // false = stop spinning and retract
};

inline constexpr std::size_t kMaxDeviceIdLength = 32;
inline constexpr double kAxisNormTolerance = 1e-3;  // | |axis| - 1 | allowed

}  // namespace rotamag::motor
