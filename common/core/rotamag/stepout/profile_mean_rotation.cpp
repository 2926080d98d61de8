#include "rotamag/stepout/profile_mean_rotation.h"

#include <cmath>
#include <queue>
#include <stdexcept>
#include <vector>

#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/soft_magnetization.h"
#include "rotamag/stepout/soft_stepout.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {

namespace {

struct Locked {};  // thrown inside the quadrature when alpha' <= 0 somewhere: the lag has a fixed point

// One Simpson panel [a, b] with its halves evaluated: err = |halves - whole| estimates the halves' error x 15.
struct Panel {
  double a, b, fa, fm, fb, whole, halves, flm, frm, err;
};

Panel panel(const std::function<double(double)>& inv, double a, double b, double fa, double fm, double fb) {
  const double m = 0.5 * (a + b);
  const double flm = inv(0.5 * (a + m)), frm = inv(0.5 * (m + b));
  const double whole = (b - a) / 6 * (fa + 4 * fm + fb);
  const double halves = (b - a) / 12 * (fa + 4 * flm + 2 * fm + 4 * frm + fb);
  return {a, b, fa, fm, fb, whole, halves, flm, frm, std::abs(halves - whole)};
}

// Globally adaptive Simpson on 1 / g: always splits the panel with the largest error, so the work goes where the
// integrand peaks (just above step-out) or has a kink (a soft body at the onset of saturation), where a fixed
// grid converges slowly. Stops at a relative error 1e-12 or after ~4M evaluations (just above step-out g loses
// digits to cancellation; the mean's error is then ~ sqrt(omega_h^2 - omega_so^2) / omega_h times T's, tiny).
double slipPeriodQuadrature(const std::function<double(double)>& inv, double period) {
  auto worse = [](const Panel& x, const Panel& y) { return x.err < y.err; };
  std::priority_queue<Panel, std::vector<Panel>, decltype(worse)> panels(worse);
  double total = 0.0, err = 0.0;
  const int pieces = 64;  // start on a grid so a narrow peak is not stepped over
  for (int i = 0; i < pieces; ++i) {
    const double a = period * i / pieces, b = period * (i + 1) / pieces;
    const Panel p = panel(inv, a, b, inv(a), inv(0.5 * (a + b)), inv(b));
    total += p.halves;
    err += p.err;
    panels.push(p);
  }
  for (long evals = 0; err > 1e-12 * 15 * total && evals < (4L << 20); evals += 4) {
    const Panel p = panels.top();
    panels.pop();
    const double m = 0.5 * (p.a + p.b);
    const Panel l = panel(inv, p.a, m, p.fa, p.flm, p.fm), r = panel(inv, m, p.b, p.fm, p.frm, p.fb);
    total += l.halves + r.halves - p.halves;
    err += l.err + r.err - p.err;
    panels.push(l);
    panels.push(r);
  }
  // Richardson: each panel's halves + (halves - whole) / 15.
  double t = 0.0;
  for (; !panels.empty(); panels.pop()) t += panels.top().halves + (panels.top().halves - panels.top().whole) / 15;
  return t;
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
    return field_rate - period / slipPeriodQuadrature(inv, period);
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
