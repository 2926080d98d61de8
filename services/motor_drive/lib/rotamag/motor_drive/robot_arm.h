#pragma once
// The robot controller interface of the canopen motor port: the arm that carries the magnet holder, as a
// streamed Cartesian pose servo (docs/drive.md "canopen port"). The motor drive's allocator already limits the
// pose's speed and acceleration and keeps it in the workspace box, so an arm only has to follow. A real arm
// implements this over its controller's streaming interface (e.g. a Motoman MotoPlus/HSE or a UR RTDE /
// servoj-style stream: commandPose() -> the controller's Cartesian target each cycle, readPose() <- its
// measured TCP pose, faulted() <- its protective/emergency stop); the tests use a fake (tests/unit/motor_drive).
#include <string>

#include "rotamag/util/types.h"

namespace rotamag::motor {

class RobotArm {
 public:
  virtual ~RobotArm() = default;
  // The pose target of this cycle (world: magnet centre and world_R_holder), `velocity` as feed-forward. The
  // arm follows it in every state, the drive's safe state included (then it is the retract point, already
  // rate-limited by the drive); `spinning` = false says the spin stage is stopped / disabled (informational).
  // A faulted arm holds where it is. Throws std::runtime_error on a communication error.
  virtual void commandPose(const Vec3& position, const Quat& orientation, const Vec3& velocity, bool spinning) = 0;
  // The measured pose; false when this arm does not measure or nothing new arrived.
  virtual bool readPose(Vec3& position, Quat& orientation) = 0;
  // A latched fault of the arm (protective stop, lost stream), and its explicit reset.
  virtual bool faulted() const = 0;
  virtual std::string faultReason() const = 0;
  virtual void resetFault() = 0;
  virtual std::string name() const = 0;
};

// `arm: none`: the holder sits on a fixed mount (a bench-top motor test). Pose commands go nowhere, nothing is
// measured, it never faults: the drive's retract is then only the spin stop (docs/drive.md says when that is
// safe: the magnet far from any device).
class FixedMount : public RobotArm {
 public:
  void commandPose(const Vec3&, const Quat&, const Vec3&, bool) override {}
  bool readPose(Vec3&, Quat&) override { return false; }
  bool faulted() const override { return false; }
  std::string faultReason() const override { return {}; }
  void resetFault() override {}
  std::string name() const override { return "fixed mount"; }
};

}  // namespace rotamag::motor
