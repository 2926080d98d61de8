#pragma once
// The coil drive's allocator (the drive core's first seam, rotamag/drive_core/allocator.h): validated
// rotating-field setpoints -> phase-continuous rotating field (RotatingFieldSynthesizer, signed Omega through
// zero) -> field-to-current allocation under current and voltage limits (FieldAllocator, seed ch.2 sec.4.1)
// -> three channel currents i = K^-1 B and rates di/dt = K^-1 dB/dt.
// Const model (FieldAllocator, K^-1) apart from the mutable reference (the synthesiser, the request).
#include <cstdint>
#include <string>

#include "rotamag/control/field_allocation.h"
#include "rotamag/control/rotating_field.h"
#include "rotamag/drive/drive_config.h"
#include "rotamag/drive/setpoint.h"
#include "rotamag/drive_core/allocator.h"

namespace rotamag::drive {

class CoilAllocator : public SetpointAllocator<FieldSetpoint> {
 public:
  // `allocator` must outlive this object.
  CoilAllocator(const DriveConfig& config, const FieldAllocator& allocator);

  int outputCount() const override { return 3; }
  OutputLimits outputLimits(int c) const override;  // |i_c| <= max_current (the amplifier's continuous rating)
  void step(double dt, OutputFrame& out) override;
  void rampToZero(double within) override;
  void clearRequest() override { requested_magnitude_ = 0; }
  void halt() override;
  bool atZero() const override { return synth_.isZero(); }

  std::string validate(const FieldSetpoint& sp) const override { return validateSetpoint(sp, setpoint_limits_); }
  bool enables(const FieldSetpoint& sp) const override { return sp.enable; }
  Grant apply(const FieldSetpoint& sp) override;
  std::string grantDetail() const override;
  // Streamed output: the synthesiser and the allocation stepped on a copy (docs/drive.md "Streamed output").
  int lookahead(double period, int count, OutputSchedule& out) const override {
    return lookaheadByCopy(*this, period, count, out);
  }
  // The amplifiers ramped to zero while the drive stalled: the field restarts from zero (axis and in-plane
  // direction kept) and slews back to the target at the synthesiser's limits, as after a soft start.
  void resumeFrom(const OutputFrame& played) override;

  const RotatingFieldSynthesizer& synthesizer() const { return synth_; }
  const FieldAllocator& allocator() const { return allocator_; }
  const Mat3& ampPerField() const { return amp_per_field_; }
  double requestedMagnitude() const { return requested_magnitude_; }  // [T] of the last applied setpoint
  uint64_t feasibilityCaps() const { return feasibility_caps_; }

 private:
  const FieldAllocator& allocator_;
  const Mat3 amp_per_field_;  // K^-1
  const SetpointLimits setpoint_limits_;
  const double ramp_down_rate_;
  RotatingFieldSynthesizer synth_;
  double requested_magnitude_ = 0;
  double last_omega_ = 0;          // of the last applied setpoint (grantDetail)
  RotatingAllocation last_grant_;
  uint64_t feasibility_caps_ = 0;  // ticks where the present axis/Omega capped |B| below the target grant
};

}  // namespace rotamag::drive
