#pragma once
// `rotamag teleop` configuration (deploy/config/teleop.yaml, docs/cli.md "Teleop"): which gamepad axes move the
// device along world x, y, z, the dead-man button, dead zone, speed scale, publishing rate and the timeouts.
#include <array>
#include <cstdint>
#include <string>

namespace rotamag::teleop {

struct AxisMapping {
  bool mapped = false;
  std::string name;      // "ABS_X" ...
  uint16_t code = 0;
  bool invert = false;   // full positive deflection commands -speed_scale (a stick's y is down-positive)
};

struct TeleopConfig {
  std::string device_id = "swimmer1";       // the device commanded
  std::string input = "/dev/input/event0";  // evdev node of the gamepad (a /dev/input/by-id link works)
  double rate_hz = 20;                      // at most this many velocity commands per second
  double command_timeout = 0.5;             // [s] each command's lease: the planner stops the motion when no newer
                                            // command comes within it (teleop killed); >= 2 / rate_hz
  double input_timeout = 2.0;               // [s] no input event for this long: zero velocity (a frozen or
                                            // unplugged device); 0 = never
  std::string deadman_name = "BTN_TL";      // held to move; released: zero velocity at once
  uint16_t deadman_code = 0;
  double dead_zone = 0.1;                   // fraction of full deflection read as zero, [0, 1)
  double speed_scale = 0.3e-3;              // [m/s] at full deflection (the command's norm never exceeds it)
  std::array<AxisMapping, 3> axes;          // world x, y, z
};

// Throws rotamag::ConfigError naming the file, line and key; unknown keys are rejected.
TeleopConfig loadTeleopConfig(const std::string& path);
// The checks of loadTeleopConfig on a config built in code (std::invalid_argument).
void validate(const TeleopConfig& c);

}  // namespace rotamag::teleop
