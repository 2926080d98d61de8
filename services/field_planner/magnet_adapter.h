#pragma once
// The field planner's DDS adapter for the permanent-magnet rig (`rig: magnet`): wires rotamag_planner's
// MagnetPlanner to its topics (magnet task, device pose, magnet state, drive control in; magnet setpoint and
// magnet planner status out). main.cpp picks it by the file's `rig`.
#include <string>

namespace rotamag {

// Runs until shutdown is requested; returns the process exit code.
int runMagnetPlanner(const std::string& config_path);

}  // namespace rotamag
