#include "rotamag/motor_drive/canopen_motor_port.h"

#include <stdexcept>
#include <utility>

namespace rotamag::motor {

CanopenMotorPort::CanopenMotorPort(const Cia402Config& axis_config, CanTransport& transport, RobotArm& arm,
                                   const Vec3& retract_position, Clock clock)
    : MotorPort(retract_position), axis_(axis_config, transport), transport_(transport), arm_(arm),
      clock_(std::move(clock)) {
  if (!clock_) throw std::invalid_argument("canopen port: no clock");
}

std::string CanopenMotorPort::name() const {
  return "canopen:" + transport_.name() + "/node " + std::to_string(axis_.config().node_id) + "+" + arm_.name();
}

void CanopenMotorPort::writeCommand(const MagnetCommandData& cmd) {
  const bool faulted = axis_.faulted() || arm_.faulted();
  if (faulted && fault_reported_ && cmd.enabled) {
    // The drive core writes again after a reported fault only once the operator re-armed it: the explicit reset.
    axis_.requestFaultReset();
    arm_.resetFault();
    fault_reported_ = false;
  }
  // A faulted or not-enabled axis sends quick stop with zero velocity inside cycle(); a faulted arm holds.
  const bool run = cmd.enabled && !axis_.faulted() && !arm_.faulted();
  axis_.cycle(clock_(), run, cmd.spin_angle, cmd.spin_rate);
  try {
    arm_.commandPose(cmd.position, cmd.orientation, cmd.velocity, run);
  } catch (const std::exception&) {
    if (!arm_.faulted()) throw;  // an arm that did not latch its own fault: report this error directly
  }
  if ((axis_.faulted() || arm_.faulted()) && !fault_reported_) {
    fault_reported_ = true;
    throw std::runtime_error(axis_.faulted() ? "axis fault: " + axis_.faultReason()
                                             : "arm " + arm_.name() + " fault: " + arm_.faultReason());
  }
}

bool CanopenMotorPort::readState(MagnetStateData& s) {
  bool fresh = false;
  if (axis_.hasFeedback() && axis_.feedbackCount() != read_feedback_) {
    read_feedback_ = axis_.feedbackCount();
    s.spin_angle = axis_.measuredAngle();
    s.spin_rate = axis_.measuredRate();
    fresh = true;
  }
  Vec3 p;
  Quat q;
  if (arm_.readPose(p, q)) {
    s.position = p;
    s.orientation = q;
    fresh = true;
  }
  return fresh;
}

}  // namespace rotamag::motor
