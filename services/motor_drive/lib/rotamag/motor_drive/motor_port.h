#pragma once
// Hardware port of the actuator-motor drive: a drive-core Port (rotamag/drive_core/port.h) whose eight outputs
// (motor_allocator.h) become one magnet command: the magnet centre and its velocity, the holder's orientation,
// the spin angle and rate. The drive logic never asks which port it has. Ports:
//   SimMotorPort        rotamag/magnet/command to the plant simulator (the executable's DDS adapter); does not
//                       measure: the plant publishes rotamag/magnet/state itself
//   RecordingMotorPort  records what was written (tests)
//   a real port (later) the seam for a robot arm + spin motor: implement writeCommand() as the arm's Cartesian
//                       pose target (position + orientation, velocity as feed-forward) and the motor
//                       controller's position/velocity target (spin angle + rate); zero() is given below. A port
//                       with encoders returns canMeasure() = true and fills readState(); the drive then has the
//                       measured pose and spin (Measurement), and its executable should publish
//                       rotamag/magnet/state from it (as the coil drive publishes rotamag/coil/state).
#include <cmath>
#include <limits>
#include <string>

#include "rotamag/drive_core/port.h"
#include "rotamag/motor_drive/motor_allocator.h"
#include "rotamag/util/types.h"

namespace rotamag::motor {

struct MagnetCommandData {
  Vec3 position = Vec3::Zero();     // [m] world
  Vec3 velocity = Vec3::Zero();     // [m/s] (feed-forward; not on the wire)
  Quat orientation = Quat::Identity();  // world_R_holder
  double spin_angle = 0;            // [rad]
  double spin_rate = 0;             // [rad/s]
  bool enabled = false;
};

// What a measuring port read (NaN where not measured).
struct MagnetStateData {
  Vec3 position = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Quat orientation = Quat(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0);
  double spin_angle = std::numeric_limits<double>::quiet_NaN();
  double spin_rate = std::numeric_limits<double>::quiet_NaN();
};

class MotorPort : public drive::Port {
 public:
  // `retract_position`: where zero() holds the magnet.
  explicit MotorPort(const Vec3& retract_position) : retract_(retract_position) {}

  // One command per loop tick; must not block for long. Throws std::runtime_error on a device error.
  virtual void writeCommand(const MagnetCommandData& cmd) = 0;
  // A measuring port: true with a new reading. Throws std::runtime_error on a device error.
  virtual bool readState(MagnetStateData& /*state*/) { return false; }

  void write(const drive::OutputFrame& out, bool enabled) final {
    MagnetCommandData& c = last_;
    for (int i = 0; i < 3; ++i) {
      c.position[i] = out.value[kOutPosition + i];
      c.velocity[i] = out.rate[kOutPosition + i];
    }
    c.orientation = Quat(out.value[kOutOrientation], out.value[kOutOrientation + 1], out.value[kOutOrientation + 2],
                         out.value[kOutOrientation + 3]);
    c.spin_angle = out.value[kOutSpin];
    c.spin_rate = out.rate[kOutSpin];
    c.enabled = enabled;
    writeCommand(c);
  }
  // The safe state: hold at the retract point, no spin, output disabled (the orientation and spin angle of the
  // last command are kept: no needless motion).
  void zero() final {
    MagnetCommandData c = last_;
    c.position = retract_;
    c.velocity.setZero();
    c.spin_rate = 0;
    c.enabled = false;
    writeCommand(c);
    last_ = c;
  }
  bool read(drive::Measurement& m) final {
    MagnetStateData s;
    if (!readState(s)) return false;
    m.count = kMotorOutputs;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.value.fill(nan);
    m.rate.fill(nan);
    for (int i = 0; i < 3; ++i) m.value[kOutPosition + i] = s.position[i];
    m.value[kOutOrientation] = s.orientation.w();
    m.value[kOutOrientation + 1] = s.orientation.x();
    m.value[kOutOrientation + 2] = s.orientation.y();
    m.value[kOutOrientation + 3] = s.orientation.z();
    m.value[kOutSpin] = s.spin_angle;
    m.rate[kOutSpin] = s.spin_rate;
    m.out_of_range = 0;
    return true;
  }

  const MagnetCommandData& lastCommand() const { return last_; }
  const Vec3& retractPosition() const { return retract_; }

 private:
  Vec3 retract_;
  MagnetCommandData last_;
};

}  // namespace rotamag::motor
