#pragma once
// The motor drive's DDS side: SimMotorPort (rotamag/magnet/command to the plant simulator), conversions between
// the wire types (idl/magnet.idl) and the DDS-free drive types, and the inbox that hands samples from the DDS
// threads to the loop thread.
#include <mutex>
#include <string>
#include <vector>

#include <rotamag/msg/magnet.h>
#include <rotamag/msg/magnetPubSubTypes.h>

#include "rotamag/drive_core/setpoint_inbox.h"
#include "rotamag/dds/node.h"
#include "rotamag/motor_drive/magnet_setpoint.h"
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/motor_port.h"

namespace rotamag::motor {

// Publishes every command on rotamag/magnet/command (role stream) for the plant simulator (or a robot bridge).
// zero() publishes the hold at the retract point with spin rate 0 and enabled = false. It does not measure:
// the plant publishes rotamag/magnet/state itself.
// With safe_speed > 0 it streams (docs/drive.md "Streamed output"): each command carries the drive's next samples,
// which the plant's arm and motor play on their own; zero() and disabled commands carry no schedule.
class SimMotorPort : public MotorPort {
 public:
  // `monotonic_ticks`: as SimCoilPort (a schedule is stamped at its tick instant on the wall clock).
  SimMotorPort(dds::Writer<msg::MagnetCommand>& writer, const Vec3& retract_position, double safe_speed = 0,
               bool monotonic_ticks = false);
  void writeCommand(const MagnetCommandData& cmd) override;
  std::string name() const override { return std::string("sim:") + dds::topic::kMagnetCommand; }
  bool acceptsSchedule() const override { return safe_speed_ > 0; }
  void writeSchedule(const drive::OutputSchedule& s, bool enabled) override;

 private:
  dds::Writer<msg::MagnetCommand>& writer_;
  msg::MagnetCommand sample_;
  double safe_speed_ = 0;
  bool with_schedule_ = false;  // the next writeCommand comes from writeSchedule
  bool monotonic_ticks_ = false;
  int64_t stamp_override_ns_ = 0;
};

MagnetSetpoint fromMsg(const msg::MagnetSetpoint& m);
void toMsg(const MotorDriveStatus& s, msg::MagnetDriveStatus& out);

// Setpoints and controls in arrival order (common/drive: the same inbox for both drives).
using MotorInbox = SetpointInbox<MagnetSetpoint>;

}  // namespace rotamag::motor
