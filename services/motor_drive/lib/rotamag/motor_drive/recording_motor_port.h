#pragma once
// A MotorPort that keeps what it was told (tests): the last command, counts and, up to a capacity reserved up
// front (no allocation in the loop), the history of commands.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rotamag/motor_drive/motor_port.h"

namespace rotamag::motor {

class RecordingMotorPort : public MotorPort {
 public:
  struct Sample {
    MagnetCommandData cmd;
    bool zero_call = false;  // written by zero() (the drive core writes enabled = true otherwise)
  };

  RecordingMotorPort(const Vec3& retract_position, std::size_t history_capacity = 0);

  void writeCommand(const MagnetCommandData& cmd) override;
  std::string name() const override { return "recording"; }

  const Sample& last() const { return last_; }
  const std::vector<Sample>& history() const { return history_; }
  uint64_t writes() const { return writes_; }
  uint64_t zeros() const { return zeros_; }
  void clearHistory() { history_.clear(); }
  // Makes the next `n` commands throw std::runtime_error (device error injection).
  void failNext(int n) { fail_next_ = n; }

 private:
  std::size_t capacity_;
  std::vector<Sample> history_;
  Sample last_;
  uint64_t writes_ = 0;
  uint64_t zeros_ = 0;
  int fail_next_ = 0;
};

}  // namespace rotamag::motor
