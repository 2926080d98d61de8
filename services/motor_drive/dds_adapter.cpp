#include "dds_adapter.h"

#include <algorithm>
#include <cmath>

#include "rotamag/clock/clock.h"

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

SimMotorPort::SimMotorPort(dds::Writer<msg::MagnetCommand>& writer, const Vec3& retract_position, double safe_speed,
                           bool monotonic_ticks)
    : MotorPort(retract_position), writer_(writer), safe_speed_(safe_speed), monotonic_ticks_(monotonic_ticks) {
  sample_.header().frame_id("world");
  dds::toMsg(retract_position, sample_.safe_position());
  sample_.safe_speed(safe_speed);
  sample_.schedule().reserve(drive::kMaxScheduleSamples);  // the loop does not allocate
}

void SimMotorPort::writeSchedule(const drive::OutputSchedule& s, bool enabled) {
  auto& out = sample_.schedule();
  out.resize(static_cast<std::size_t>(s.count));  // within the reserved capacity
  for (int j = 0; j < s.count; ++j) {
    const drive::OutputFrame& f = s.samples[j];
    msg::MagnetSample& m = out[j];
    dds::toMsg(Vec3(f.value[kOutPosition], f.value[kOutPosition + 1], f.value[kOutPosition + 2]), m.position());
    dds::toMsg(Vec3(f.rate[kOutPosition], f.rate[kOutPosition + 1], f.rate[kOutPosition + 2]), m.velocity());
    m.orientation().w(f.value[kOutOrientation]);
    m.orientation().x(f.value[kOutOrientation + 1]);
    m.orientation().y(f.value[kOutOrientation + 2]);
    m.orientation().z(f.value[kOutOrientation + 3]);
    m.orientation_rate().w(f.rate[kOutOrientation]);
    m.orientation_rate().x(f.rate[kOutOrientation + 1]);
    m.orientation_rate().y(f.rate[kOutOrientation + 2]);
    m.orientation_rate().z(f.rate[kOutOrientation + 3]);
    m.spin_angle(f.value[kOutSpin]);
    m.spin_rate(f.rate[kOutSpin]);
  }
  sample_.schedule_period(s.period);
  with_schedule_ = true;
  if (monotonic_ticks_)  // stamped at the tick (samples[0]'s instant), not at the write
    stamp_override_ns_ = dds::nowNs() - (rotamag::monotonicNs() - static_cast<int64_t>(std::llround(s.start * 1e9)));
  write(s.samples[0], enabled);  // MotorPort keeps it as the last command (zero() starts from it)
}

void SimMotorPort::writeCommand(const MagnetCommandData& cmd) {
  if (!with_schedule_ || !cmd.enabled) {
    sample_.schedule().clear();
    sample_.schedule_period(0);
  }
  with_schedule_ = false;
  sample_.header().stamp_ns(stamp_override_ns_ != 0 ? stamp_override_ns_ : dds::nowNs());
  stamp_override_ns_ = 0;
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
