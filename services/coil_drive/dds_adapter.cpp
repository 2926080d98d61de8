#include "dds_adapter.h"

#include <algorithm>
#include <limits>

#include "rotamag/dds/msg_convert.h"

namespace rotamag::drive {

SimCoilPort::SimCoilPort(dds::Writer<msg::CoilCommand>& writer) : writer_(writer) {
  sample_.header().frame_id("coils");
}

void SimCoilPort::writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) {
  sample_.header().stamp_ns(dds::nowNs());
  for (int c = 0; c < 3; ++c) {
    sample_.current()[c] = currents[c];
    sample_.current_rate()[c] = rates[c];
  }
  sample_.enabled(enabled);
  sample_.source_frame_stamp_ns(enabled ? source_frame_stamp_ns_ : 0);
  // best-effort stream: a refused sample is counted on health by the Writer; the next tick sends a fresh one
  writer_.write(sample_);
}

void SimCoilPort::zero() { writeCurrents(Vec3::Zero(), Vec3::Zero(), false); }

FieldSetpoint fromMsg(const msg::RotatingFieldSetpoint& m) {
  FieldSetpoint sp;
  sp.device_id = m.device_id().to_string();
  sp.axis = dds::fromMsg(m.axis());
  sp.angular_velocity = m.angular_velocity();
  sp.magnitude = m.magnitude();
  sp.phase_reference = dds::fromMsg(m.phase_reference());
  sp.enable = m.enable();
  sp.source_frame_stamp_ns = m.source_frame_stamp_ns();
  return sp;
}

// The drive core's modes are the IDL's DriveMode (idl/coil.idl), value for value.
static_assert(static_cast<int>(DriveMode::kDisabled) == msg::DRIVE_DISABLED &&
                  static_cast<int>(DriveMode::kIdle) == msg::DRIVE_IDLE &&
                  static_cast<int>(DriveMode::kRunning) == msg::DRIVE_RUNNING &&
                  static_cast<int>(DriveMode::kWatchdog) == msg::DRIVE_WATCHDOG &&
                  static_cast<int>(DriveMode::kFault) == msg::DRIVE_FAULT,
              "DriveMode (drive core) and msg::DriveMode (idl/coil.idl) differ");

void toMsg(const DriveStatusData& s, msg::DriveStatus& out) {
  out.header().stamp_ns(dds::nowNs());
  out.header().frame_id("world");
  out.mode(static_cast<msg::DriveMode>(s.mode));
  dds::toMsg(s.axis, out.axis());
  out.angular_velocity(s.angular_velocity);
  out.magnitude(s.magnitude);
  out.requested_magnitude(s.requested_magnitude);
  out.limit_scale(s.limit_scale);
  out.phase(s.phase);
  for (int c = 0; c < 3; ++c) out.current()[c] = s.currents[c];
  out.rejected_setpoints(s.rejected_setpoints);
  out.last_error(s.last_error.substr(0, 128));  // string<128>
}

void toCoilState(const DriveStatusData& s, const Mat3& field_per_amp, msg::CoilState& out) {
  out.header().stamp_ns(dds::nowNs());
  out.header().frame_id("coils");
  out.sim_time(0.0);
  for (int c = 0; c < 3; ++c) {
    out.current()[c] = s.measured_currents[c];
    out.voltage()[c] = std::numeric_limits<double>::quiet_NaN();
  }
  dds::toMsg(Vec3(field_per_amp * s.measured_currents), out.field_at_center());
  out.fault_flags(0);
}

}  // namespace rotamag::drive
