// Replay rules (replay_rules.h).
#include "replay_rules.h"

#include <stdexcept>

#include "rotamag/dds/node.h"

namespace rotamag::cli {

namespace topic = rotamag::dds::topic;

bool isActuationTopic(const std::string& t) {
  return t == topic::kFieldSetpoint || t == topic::kCoilCommand || t == topic::kMagnetSetpoint ||
         t == topic::kMagnetCommand || t == topic::kDriveControl;
}

bool isOperatorCommandTopic(const std::string& t) {
  return t == topic::kVelocityCommand || t == topic::kPositionGoal || t == topic::kMagnetTask ||
         t == topic::kDriveControl || t == topic::kOperatorAck;
}

bool isClockTopic(const std::string& t) { return t == topic::kClockTick || t == topic::kClockAck; }

int replayDomain(std::optional<int> option, int environment_domain) {
  const int d = option ? *option : environment_domain + 1;
  if (d < 0 || d > 232) {
    throw std::invalid_argument("replay domain " + std::to_string(d) + " is outside 0..232" +
                                (option ? "" : " (ROTAMAG_DOMAIN_ID + 1): pass --domain"));
  }
  return d;
}

std::string replayRole(const std::string& t, bool reliable, bool transient_local) {
  if (t == topic::kCameraFrame) return "frame";
  if (isClockTopic(t)) return "clock";
  // Operator commands and their answers are transient-local too, but keep-last 16 (a burst of commands), not 1.
  if (isOperatorCommandTopic(t)) return "command";
  if (transient_local) return "state";
  if (t == topic::kFieldSetpoint || t == topic::kMagnetSetpoint) return "setpoint";
  return reliable ? "command" : "stream";
}

}  // namespace rotamag::cli
