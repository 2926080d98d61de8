#include "rotamag/stepout/lag_dynamics.h"

#include <cmath>
#include <stdexcept>

#include "rotamag/stepout/arguments.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

namespace {
double harmonic(BodyKind kind) { return kind == BodyKind::soft ? 2.0 : 1.0; }
}  // namespace

double torquePeriod(BodyKind kind) { return 2.0 * kPi / harmonic(kind); }

// ch.3 eq 2.
double bodyRotationRate(BodyKind kind, double stepout_rate, double alpha) {
  return stepout_rate * std::sin(harmonic(kind) * alpha);
}

double lagRate(BodyKind kind, double field_rate, double stepout_rate, double alpha) {
  return field_rate - bodyRotationRate(kind, stepout_rate, alpha);
}

double synchronousLag(BodyKind kind, double field_rate, double stepout_rate) {
  requireNonNegative("field_rate", field_rate);
  requirePositive("stepout_rate", stepout_rate);
  if (field_rate > stepout_rate)
    throw std::invalid_argument("'field_rate' is above 'stepout_rate': the body has no synchronous lag");
  // The root with d(alpha')/d(alpha) < 0 is stable: k alpha in [0, pi/2].
  return std::asin(field_rate / stepout_rate) / harmonic(kind);
}

double slipPeriod(BodyKind kind, double field_rate, double stepout_rate) {
  requireNonNegative("field_rate", field_rate);
  requirePositive("stepout_rate", stepout_rate);
  if (!(field_rate > stepout_rate))
    throw std::invalid_argument("'field_rate' must be above 'stepout_rate' for the body to slip");
  // ∫_0^{2pi} dx / (a - b sin x) = 2 pi / sqrt(a^2 - b^2); with x = k alpha the lag period is 2 pi / k.
  return torquePeriod(kind) /
         std::sqrt((field_rate - stepout_rate) * (field_rate + stepout_rate));
}

}  // namespace rotamag::stepout
