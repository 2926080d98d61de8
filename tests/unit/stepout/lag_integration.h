#pragma once
// Independent check of the closed forms of seed ch.3: integrate the 1-DOF lag dynamics (eq 2)
// alpha' = omega_h - f(alpha) with fixed-step RK4 and measure the mean body rate theta' = omega_h - alpha'
// directly, between the first and the last time alpha crosses a multiple of the torque period (so partial
// slips do not bias it), or over the tail of a run that locks to the field.
#include <cmath>
#include <functional>

namespace rotamag::stepout::testing {

struct MeasuredRotation {
  double mean_rate = 0.0;   // [rad/s]
  double final_lag = 0.0;   // [rad], unwrapped
  int slips = 0;            // torque periods slipped in the measuring window
};

inline MeasuredRotation integrateLag(const std::function<double(double)>& f, double period, double field_rate,
                                     double dt, double duration) {
  auto g = [&](double a) { return field_rate - f(a); };
  double alpha = 0.0, t = 0.0;
  int next = 1;
  double t_first = -1.0, t_last = -1.0;
  int k_first = 0, k_last = 0;
  // Lock: theta over the last half of the run.
  const long n = static_cast<long>(std::ceil(duration / dt));
  double alpha_half = 0.0, t_half = 0.0;
  for (long i = 0; i < n; ++i) {
    const double k1 = g(alpha), k2 = g(alpha + 0.5 * dt * k1), k3 = g(alpha + 0.5 * dt * k2),
                 k4 = g(alpha + dt * k3);
    const double a_next = alpha + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    while (a_next >= next * period) {  // crossing: linear interpolation inside the step
      const double tc = t + dt * (next * period - alpha) / (a_next - alpha);
      if (t_first < 0) t_first = tc, k_first = next;
      t_last = tc, k_last = next;
      ++next;
    }
    alpha = a_next;
    t += dt;
    if (i == n / 2) alpha_half = alpha, t_half = t;
  }
  MeasuredRotation m;
  m.final_lag = alpha;
  m.slips = k_last - k_first;
  if (m.slips >= 2) {
    const double span = t_last - t_first;
    m.mean_rate = field_rate - m.slips * period / span;  // theta = omega_h t - alpha
  } else {
    m.mean_rate = field_rate - (alpha - alpha_half) / (t - t_half);
  }
  return m;
}

}  // namespace rotamag::stepout::testing
