#include "rotamag/stepout/profile_mean_rotation.h"

#include <cmath>
#include <stdexcept>

#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/soft_magnetization.h"
#include "rotamag/stepout/soft_stepout.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

namespace {

struct Locked {};  // thrown inside the quadrature when alpha' <= 0 somewhere: the lag has a fixed point

// Adaptive Simpson on 1 / g: refines where the integrand peaks (near step-out) or has a kink (a soft body at the
// onset of saturation), where a fixed grid converges slowly.
double simpson(const std::function<double(double)>& inv, double a, double b, double fa, double fm, double fb,
               double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = inv(lm), frm = inv(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::abs(delta) <= 15 * tol) return left + right + delta / 15;
  return simpson(inv, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson(inv, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

}  // namespace

double profileMeanRotationRate(const std::function<double(double)>& f, double period, double field_rate) {
  requirePositive("period", period);
  requireNonNegative("field_rate", field_rate);
  auto inv = [&](double a) {
    const double g = field_rate - f(a);
    if (!(g > 0.0)) throw Locked{};
    return 1.0 / g;
  };
  try {
    // A coarse look for a root of alpha' first, and the scale of the slip period for the tolerance.
    const int n = 1024;
    double coarse = 0.0;
    for (int i = 0; i < n; ++i) coarse += inv(period * i / n);
    coarse *= period / n;
    double t = 0.0;
    const int pieces = 16;  // start the refinement on a grid so a narrow peak is not stepped over
    for (int i = 0; i < pieces; ++i) {
      const double a = period * i / pieces, b = period * (i + 1) / pieces;
      const double fa = inv(a), fm = inv(0.5 * (a + b)), fb = inv(b);
      t += simpson(inv, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), 1e-13 * coarse / pieces, 40);
    }
    return field_rate - period / t;
  } catch (const Locked&) {
    return field_rate;
  }
}

double softMeanRotationRate(const SoftBody& body, double field, double rotational_drag, double field_rate) {
  // Locked at or below the body's own step-out (the maximum of its torque profile).
  if (field_rate <= softStepOutRate(body, field, rotational_drag)) {
    requireNonNegative("field_rate", field_rate);
    return field_rate;
  }
  return profileMeanRotationRate(
      [&](double a) { return softMagneticTorque(body, field, a) / rotational_drag; }, kPi, field_rate);
}

}  // namespace rotamag::stepout
