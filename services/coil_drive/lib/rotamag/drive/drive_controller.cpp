#include "rotamag/drive/drive_controller.h"

namespace rotamag::drive {
namespace {

// validate() before anything is built from the config, so a bad value is reported by its key.
const DriveConfig& validated(const DriveConfig& c) {
  validate(c);
  return c;
}

}  // namespace

FieldAllocator makeDriveAllocator(const CoilConfig& coils, const DriveConfig& drive) {
  return FieldAllocator(coils.field_per_amp, coils.channelLimits(), drive.allocation_margin);
}

DriveController::DriveController(const DriveConfig& config, const FieldAllocator& allocator, CoilPort& port)
    : config_(validated(config)), coil_(config_, allocator), core_(config_.coreConfig(), coil_, port) {
  updateStatus();
}

SetpointResult DriveController::applySetpoint(const FieldSetpoint& sp, double now) {
  SetpointResult r = core_.applySetpoint(sp, now);
  updateStatus();
  return r;
}

ControlResult DriveController::applyControl(bool enable, const std::string& reason, double now) {
  const ControlResult r = core_.applyControl(enable, reason, now);
  updateStatus();
  return r;
}

void DriveController::requestShutdown() {
  core_.requestShutdown();
  updateStatus();
}

void DriveController::tick(double now) {
  core_.tick(now);
  updateStatus();
}

void DriveController::updateStatus() {
  const CoreStatus& c = core_.status();
  const RotatingFieldSynthesizer& synth = coil_.synthesizer();
  status_.mode = c.mode;
  status_.axis = synth.axis();
  status_.angular_velocity = synth.omega();
  status_.magnitude = synth.magnitude();
  status_.requested_magnitude = coil_.requestedMagnitude();
  status_.limit_scale = c.limit_scale;
  if (status_.limiting != c.limiting) status_.limiting = c.limiting;
  status_.phase = synth.phase();
  for (int k = 0; k < kCoilChannels; ++k) {
    status_.currents[k] = c.outputs.value[k];
    status_.current_rates[k] = c.outputs.rate[k];
  }
  status_.output_enabled = c.output_enabled;
  status_.currents_measured = c.measured.valid;
  if (c.measured.valid) {
    for (int k = 0; k < kCoilChannels; ++k) status_.measured_currents[k] = c.measured.value[k];
    status_.measured_out_of_range = c.measured.out_of_range;
    status_.measured_at = c.measured.time;
  }
  status_.ticks = c.ticks;
  status_.accepted_setpoints = c.accepted_setpoints;
  status_.rejected_setpoints = c.rejected_setpoints;
  status_.watchdog_trips = c.watchdog_trips;
  status_.feasibility_caps = coil_.feasibilityCaps();
  status_.hard_clamps = c.hard_clamps;
  status_.port_errors = c.port_errors;
  status_.read_errors = c.read_errors;
  if (status_.last_error != c.last_error) status_.last_error = c.last_error;
}

}  // namespace rotamag::drive
