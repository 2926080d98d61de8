#pragma once
// `port: canopen` (docs/drive.md "canopen port"): the spin motor as a CiA 402 axis over a CAN transport
// (cia402_axis.h) and the magnet's pose through a RobotArm (robot_arm.h), as one MotorPort. It measures: read()
// gives the encoder's spin angle and rate and, when the arm measures, its pose.
//
// Fault handling against the drive core (rotamag/drive_core/drive_core.h): a fault of the axis or the arm is
// reported once by throwing std::runtime_error from the next writeCommand() (the safe frames are sent first),
// so the core goes to fault and calls zero() every tick, which keeps sending quick stop / zero velocity. The
// core leaves fault only on the operator's DriveControl enable; the first write after a reported fault is
// therefore the explicit re-arm, and only then does the port send the fault reset (controlword bit 7 edge)
// and re-enable. A disabled core calls zero(): quick stop, target velocity 0, the arm holding.
#include <functional>
#include <string>

#include "rotamag/motor_drive/can_transport.h"
#include "rotamag/motor_drive/cia402_axis.h"
#include "rotamag/motor_drive/motor_port.h"
#include "rotamag/motor_drive/robot_arm.h"

namespace rotamag::motor {

class CanopenMotorPort : public MotorPort {
 public:
  using Clock = std::function<double()>;  // monotonic [s]
  // `transport` and `arm` must outlive the port. Throws std::invalid_argument on a bad axis config.
  CanopenMotorPort(const Cia402Config& axis_config, CanTransport& transport, RobotArm& arm,
                   const Vec3& retract_position, Clock clock);

  void writeCommand(const MagnetCommandData& cmd) override;
  bool readState(MagnetStateData& state) override;
  bool canMeasure() const override { return true; }
  std::string name() const override;

  const Cia402Axis& axis() const { return axis_; }
  bool faultReported() const { return fault_reported_; }

 private:
  Cia402Axis axis_;
  CanTransport& transport_;
  RobotArm& arm_;
  Clock clock_;
  bool fault_reported_ = false;
  uint64_t read_feedback_ = 0;  // axis feedback count at the last read
};

}  // namespace rotamag::motor
