#include "rotamag/stepout/soft_stepout.h"

#include <cmath>

#include "rotamag/stepout/apparent_susceptibility.h"
#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/soft_magnetization.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

SoftTorqueMaximum softMaximumTorque(const SoftBody& body, double field) {
  body.validate();
  requirePositive("field", field);
  auto tau = [&](double a) { return softMagneticTorque(body, field, a); };
  // The torque is positive on (0, pi/2) and vanishes at both ends; scan, then golden-section refine the best
  // bracket (the scan guards against a second, lower hump in the partly saturated regime).
  const int n = 64;
  int best = 1;
  double best_tau = tau(0.5 * kPi / n);
  for (int i = 2; i < n; ++i) {
    const double t = tau(0.5 * kPi * i / n);
    if (t > best_tau) best_tau = t, best = i;
  }
  double a = 0.5 * kPi * (best - 1) / n, b = 0.5 * kPi * (best + 1) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = tau(x1), f2 = tau(x2);
  while (b - a > 1e-10) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = tau(x2);
    } else {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = tau(x1);
    }
  }
  const double alpha = 0.5 * (a + b);
  return {tau(alpha), alpha};
}

double softStepOutRate(const SoftBody& body, double field, double rotational_drag) {
  requirePositive("rotational_drag", rotational_drag);
  return softMaximumTorque(body, field).torque / rotational_drag;
}

// ch.3 eq 4, first line, with the factor the printed form lacks (derived from eq 1: see the header).
double softStepOutRateBelowSaturation(const SoftBody& body, double field, double rotational_drag) {
  body.validate();
  requirePositive("field", field);
  requirePositive("rotational_drag", rotational_drag);
  const ApparentSusceptibility x = apparentSusceptibility(body.susceptibility, body.n_axial, body.n_radial);
  return kMu0 * body.volume * field * field * (x.axial - x.radial) / (2.0 * rotational_drag);
}

// ch.3 eq 4, second line (m_sat = M_s, a magnetisation).
double softStepOutRateSaturated(const SoftBody& body, double rotational_drag) {
  body.validate();
  requirePositive("rotational_drag", rotational_drag);
  const double ms = body.saturation_magnetization;
  return kMu0 * body.volume * (body.n_radial - body.n_axial) * ms * ms / (2.0 * rotational_drag);
}

double softLinearFieldLimit(const SoftBody& body) {
  body.validate();
  return body.saturation_magnetization * (1.0 / body.susceptibility + body.n_axial);
}

double softSaturatedFieldLimit(const SoftBody& body) {
  body.validate();
  const double ka = 1.0 / body.susceptibility + body.n_axial, kr = 1.0 / body.susceptibility + body.n_radial;
  return body.saturation_magnetization * std::sqrt(0.5 * (ka * ka + kr * kr));
}

}  // namespace rotamag::stepout
