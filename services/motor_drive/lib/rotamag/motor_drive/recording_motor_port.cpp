#include "rotamag/motor_drive/recording_motor_port.h"

#include <stdexcept>

namespace rotamag::motor {

RecordingMotorPort::RecordingMotorPort(const Vec3& retract_position, std::size_t history_capacity)
    : MotorPort(retract_position), capacity_(history_capacity) {
  history_.reserve(capacity_);
}

void RecordingMotorPort::writeCommand(const MagnetCommandData& cmd) {
  if (fail_next_ > 0) {
    --fail_next_;
    throw std::runtime_error("injected device error");
  }
  last_.cmd = cmd;
  last_.zero_call = !cmd.enabled;
  if (last_.zero_call) {
    ++zeros_;
  } else {
    ++writes_;
  }
  if (history_.size() < capacity_) history_.push_back(last_);
}

}  // namespace rotamag::motor
