#include "rotamag/drive/coil_allocator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rotamag::drive {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

CoilAllocator::CoilAllocator(const DriveConfig& config, const FieldAllocator& allocator)
    : allocator_(allocator),
      amp_per_field_(allocator.fieldPerAmp().inverse()),
      setpoint_limits_(config.setpointLimits()),
      ramp_down_rate_(config.ramp_down_rate),
      synth_(config.synthesisLimits()) {}

OutputLimits CoilAllocator::outputLimits(int c) const {
  OutputLimits l;
  l.max_abs = allocator_.limits()[c].max_current;
  l.max_abs_rate = kUnbounded;  // the voltage limit binds the rate; the allocation budgets it (R i + L di/dt)
  l.quantity = "current";
  return l;
}

void CoilAllocator::rampToZero(double within) {
  // Within a finite time (shutdown): fast enough whatever the present magnitude.
  const double rate = std::isfinite(within) ? std::max(ramp_down_rate_, synth_.magnitude() / within) : ramp_down_rate_;
  synth_.rampToZero(rate);
}

void CoilAllocator::halt() {
  synth_.reset(synth_.axis(), synth_.direction());
  requested_magnitude_ = 0;
}

void CoilAllocator::resumeFrom(const OutputFrame& /*played*/) {
  // Past the schedule the amplifiers ramp to exactly zero (SafeMotion kRampToZero); a resume inside that ramp
  // finds them below the last sample, and the restart from zero is a step towards zero at most.
  const bool ramping = synth_.rampingToZero();
  const Vec3 target_axis = synth_.targetAxis();
  const double target_omega = synth_.targetOmega(), target_magnitude = synth_.targetMagnitude();
  synth_.reset(synth_.axis(), synth_.direction());
  if (!ramping && target_magnitude > 0) synth_.setTarget(target_axis, target_omega, target_magnitude);
}

Grant CoilAllocator::apply(const FieldSetpoint& sp) {
  const Vec3 axis = sp.axis.normalized();
  // Throws on a request the allocator cannot take at all: the core rejects the setpoint, target unchanged.
  const RotatingAllocation grant =
      allocateRotating(allocator_, axis, std::abs(sp.angular_velocity), sp.magnitude);  // voltage needs |Omega|
  // The allocator scales an infeasible magnitude down as a whole: axis and phase are kept (seed ch.2 sec.4.1).
  synth_.setTarget(axis, sp.angular_velocity, grant.magnitude);
  if (sp.phase_reference.cwiseAbs().maxCoeff() > 0) synth_.setPhaseReference(sp.phase_reference);
  requested_magnitude_ = sp.magnitude;
  last_omega_ = sp.angular_velocity;
  last_grant_ = grant;
  Grant g;
  g.scale = grant.scale;
  g.limiting = grant.limiting;  // empty when feasible
  return g;
}

std::string CoilAllocator::grantDetail() const {
  return "setpoint limited by " + last_grant_.limiting + ": " + num(requested_magnitude_) + " T at " + num(last_omega_) +
         " rad/s granted " + num(last_grant_.magnitude) + " T (limit_scale " + num(last_grant_.scale) + ", axis kept)";
}

void CoilAllocator::step(double dt, OutputFrame& out) {
  if (dt > 0) synth_.step(dt);

  // Feasibility at the present axis and rotation speed: an axis turn may pass through axes that allow less than
  // either end, and phase slews / turns rotate e faster than Omega (voltage V = R i + L di/dt).
  if (!synth_.isZero()) {
    const double cap = allocator_.maxRotatingMagnitude(synth_.axis(), synth_.rotationRateBound());
    if (synth_.limitMagnitude(cap)) ++feasibility_caps_;
  }

  // Currents i = K^-1 B and rates di/dt = K^-1 dB/dt (B = K i at the workspace centre, seed ch.2 sec.4.1).
  const Vec3 i = amp_per_field_ * synth_.field();
  const Vec3 di = amp_per_field_ * synth_.fieldRate();
  out.count = 3;
  for (int c = 0; c < 3; ++c) {
    out.value[c] = i[c];
    out.rate[c] = di[c];
  }
}

}  // namespace rotamag::drive
