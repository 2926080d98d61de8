#include "dds_adapter.h"

#include <algorithm>

#include "rotamag/dds/msg_convert.h"

namespace rotamag::motor {
namespace {

void quatToMsg(const Quat& q, msg::Quaternion& out) {
  out.w(q.w());
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
}

}  // namespace

SimMotorPort::SimMotorPort(dds::Writer<msg::MagnetCommand>& writer, const Vec3& retract_position)
    : MotorPort(retract_position), writer_(writer) {
  sample_.header().frame_id("world");
}

void SimMotorPort::writeCommand(const MagnetCommandData& cmd) {
  sample_.header().stamp_ns(dds::nowNs());
  dds::toMsg(cmd.position, sample_.position());
  quatToMsg(cmd.orientation, sample_.orientation());
  sample_.spin_angle(cmd.spin_angle);
  sample_.spin_rate(cmd.spin_rate);
  sample_.enabled(cmd.enabled);
  // best-effort stream: a refused sample is counted on health by the Writer; the next tick sends a fresh one
  writer_.write(sample_);
}

static_assert(static_cast<int>(SpeedLaw::kConstant) == msg::SPEED_LAW_CONSTANT &&
                  static_cast<int>(SpeedLaw::kLateralForce) == msg::SPEED_LAW_LATERAL_FORCE,
              "SpeedLaw (motor drive) and msg::SpeedLaw (idl/magnet.idl) differ");

MagnetSetpoint fromMsg(const msg::MagnetSetpoint& m) {
  MagnetSetpoint sp;
  sp.device_id = m.device_id().to_string();
  sp.position = dds::fromMsg(m.position());
  sp.rotation_axis = dds::fromMsg(m.rotation_axis());
  sp.angular_velocity = m.angular_velocity();
  sp.speed_law = static_cast<uint8_t>(m.speed_law());  // out-of-range values are rejected by validate()
  sp.device_position = dds::fromMsg(m.device_position());
  sp.device_position_valid = m.device_position_valid();
  sp.enable = m.enable();
  return sp;
}

void toMsg(const MotorDriveStatus& s, msg::MagnetDriveStatus& out) {
  out.header().stamp_ns(dds::nowNs());
  out.header().frame_id("world");
  out.mode(static_cast<msg::DriveMode>(s.mode));  // the core's modes are DriveMode's values (coil drive's adapter)
  dds::toMsg(s.position, out.position());
  dds::toMsg(s.velocity, out.velocity());
  dds::toMsg(s.target_position, out.target_position());
  dds::toMsg(s.rotation_axis, out.rotation_axis());
  dds::toMsg(s.target_rotation_axis, out.target_rotation_axis());
  out.spin_angle(s.spin_angle);
  out.spin_rate(s.spin_rate);
  out.requested_spin_rate(s.requested_spin_rate);
  out.speed_law(static_cast<msg::SpeedLaw>(s.speed_law));
  out.retracting(s.retracting);
  out.at_retract(s.at_retract);
  out.accepted_setpoints(s.accepted_setpoints);
  out.rejected_setpoints(s.rejected_setpoints);
  out.watchdog_trips(s.watchdog_trips);
  out.workspace_guards(s.workspace_guards);
  out.last_error(s.last_error.substr(0, 128));  // string<128>
}

}  // namespace rotamag::motor
