#include "dds_adapter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotamag/clock/clock.h"

#include "rotamag/dds/msg_convert.h"

namespace rotamag::drive {

SimCoilPort::SimCoilPort(dds::Writer<msg::CoilCommand>& writer, double safe_ramp_time, bool monotonic_ticks)
    : writer_(writer), safe_ramp_time_(safe_ramp_time), monotonic_ticks_(monotonic_ticks) {
  sample_.header().frame_id("coils");
  sample_.schedule().reserve(kMaxScheduleSamples);  // the loop does not allocate
}

void SimCoilPort::writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) {
  sample_.header().stamp_ns(stamp_override_ns_ != 0 ? stamp_override_ns_ : dds::nowNs());
  stamp_override_ns_ = 0;
  for (int c = 0; c < 3; ++c) {
    sample_.current()[c] = currents[c];
    sample_.current_rate()[c] = rates[c];
  }
  sample_.enabled(enabled);
  sample_.source_frame_stamp_ns(enabled ? source_frame_stamp_ns_ : 0);
  // best-effort stream: a refused sample is counted on health by the Writer; the next tick sends a fresh one
  writer_.write(sample_);
}

void SimCoilPort::zero() {
  sample_.schedule().clear();
  sample_.schedule_period(0);
  writeCurrents(Vec3::Zero(), Vec3::Zero(), false);
}

void SimCoilPort::writeSchedule(const OutputSchedule& s, bool enabled) {
  auto& out = sample_.schedule();
  out.resize(static_cast<std::size_t>(s.count));  // within the reserved capacity
  for (int j = 0; j < s.count; ++j)
    for (int c = 0; c < 3; ++c) {
      out[j].current()[c] = s.samples[j].value[c];
      out[j].current_rate()[c] = s.samples[j].rate[c];
    }
  sample_.schedule_period(s.period);
  sample_.safe_ramp_time(safe_ramp_time_);
  // The amplifiers play samples[0] at the stamp's instant: stamp the tick, not the write (which comes a few us to
  // ms later under load), so successive schedules meet exactly at the amplifiers.
  if (monotonic_ticks_)
    stamp_override_ns_ = dds::nowNs() - (rotamag::monotonicNs() - static_cast<int64_t>(std::llround(s.start * 1e9)));
  const OutputFrame& f = s.samples[0];
  writeCurrents(Vec3(f.value[0], f.value[1], f.value[2]), Vec3(f.rate[0], f.rate[1], f.rate[2]), enabled);
}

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
