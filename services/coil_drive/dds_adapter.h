#pragma once
// The coil drive's DDS side: SimCoilPort (rotamag/coil/command to the plant simulator), conversions between
// the wire types (idl/coil.idl) and the DDS-free drive types, and the inbox that hands samples from the DDS
// threads to the loop thread.
#include <mutex>
#include <string>
#include <vector>

#include <rotamag/msg/coil.h>
#include <rotamag/msg/coilPubSubTypes.h>

#include "rotamag/drive_core/setpoint_inbox.h"
#include "rotamag/dds/node.h"
#include "rotamag/drive/coil_port.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/setpoint.h"

namespace rotamag::drive {

// Publishes every command on rotamag/coil/command (role stream) for the plant simulator (or any amplifier
// bridge). zero() publishes exact zeros with enabled = false and no schedule. It does not measure: the plant
// simulator publishes rotamag/coil/state itself. With safe_ramp_time > 0 it streams (docs/drive.md "Streamed
// output"): each command carries the drive's next samples, which the simulated amplifiers play on their own.
class SimCoilPort : public CoilPort {
 public:
  // `monotonic_ticks`: the drive's tick times are CLOCK_MONOTONIC seconds (the wall clock), so a schedule's stamp is
  // moved back from the write to its tick instant (its samples[0]); false on the simulated clock (stamps are exact).
  explicit SimCoilPort(dds::Writer<msg::CoilCommand>& writer, double safe_ramp_time = 0, bool monotonic_ticks = false);
  void writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) override;
  void zero() override;
  bool acceptsSchedule() const override { return safe_ramp_time_ > 0; }
  void writeSchedule(const OutputSchedule& s, bool enabled) override;
  std::string name() const override { return std::string("sim:") + dds::topic::kCoilCommand; }
  // Provenance of the setpoint in force, copied into every command (end-to-end latency, docs/performance.md).
  void setSourceFrameStamp(int64_t stamp_ns) { source_frame_stamp_ns_ = stamp_ns; }

 private:
  dds::Writer<msg::CoilCommand>& writer_;
  msg::CoilCommand sample_;
  int64_t source_frame_stamp_ns_ = 0;
  double safe_ramp_time_ = 0;
  bool monotonic_ticks_ = false;
  int64_t stamp_override_ns_ = 0;  // != 0: the stamp of the command being written (a schedule's tick instant)
};

FieldSetpoint fromMsg(const msg::RotatingFieldSetpoint& m);
void toMsg(const DriveStatusData& s, msg::DriveStatus& out);
// rotamag/coil/state from a measuring port: the measured currents, the field K i they make at the centre (coil
// model), sim_time 0 (real hardware), voltage NaN (not measured), fault_flags 0.
void toCoilState(const DriveStatusData& s, const Mat3& field_per_amp, msg::CoilState& out);

// Setpoints and controls in arrival order (common/drive: the same inbox for both drives).
using DriveInbox = SetpointInbox<FieldSetpoint>;

}  // namespace rotamag::drive
