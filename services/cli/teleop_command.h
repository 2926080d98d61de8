#pragma once
// `rotamag teleop` (issue 11, docs/cli.md "Teleop"): gamepad -> velocity commands on
// rotamag/device/velocity_command, each with the configured lease (VelocityCommand.timeout).
#include <string>

namespace rotamag::teleop {

struct TeleopRun {
  std::string config_path;  // teleop.yaml
  std::string input;        // overrides the config's input device
  std::string replay;       // a recorded event stream instead of a device (teleop_replay.h)
  std::string record;       // also write the events read to this file
  double duration = 0;      // [s] stop after this long on the teleop's clock; 0 = until SIGINT/SIGTERM
  double wait = 5.0;        // [s] for the planner to subscribe
};

// Exit codes: 0 stopped by a signal or --duration, 2 bad configuration or recording, 3 no planner subscribed,
// 6 the input device went away (a zero velocity was sent).
int runTeleop(const TeleopRun& run);

}  // namespace rotamag::teleop
