#include "rotamag/magnet/device_phase.h"

#include <algorithm>
#include <cmath>

#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/field_rotation.h"
#include "rotamag/magnet/rk4.h"

namespace rotamag::magnet {

namespace {

using Vec2 = Eigen::Vector2d;

struct Frame {
  Vec3 u, v;        // actuator moment basis: m_a(theta) = |m_a| (cos theta u + sin theta v)
  Vec3 n, e1, e2;   // device rotation axis (= w_h) and in-plane basis
};

Frame makeFrame(const ConstantSpinSetup& s) {
  Frame f;
  const Vec3 a = s.w_a.normalized();
  f.u = a.unitOrthogonal();
  f.v = a.cross(f.u);
  f.n = fieldAxisFromActuatorAxis(a, s.p);
  f.e1 = f.n.unitOrthogonal();
  f.e2 = f.n.cross(f.e1);
  return f;
}

Vec3 actuatorMoment(const ConstantSpinSetup& s, const Frame& f, double theta) {
  return s.m_a_norm * (std::cos(theta) * f.u + std::sin(theta) * f.v);
}

Vec3 deviceMoment(const ConstantSpinSetup& s, const Frame& f, double phi) {
  return s.m_d_norm * (std::cos(phi) * f.e1 + std::sin(phi) * f.e2);
}

double fieldAngle(const Frame& f, const Vec3& h) { return std::atan2(h.dot(f.e2), h.dot(f.e1)); }

double wrapPi(double x) { return x - 2.0 * kPi * std::round(x / (2.0 * kPi)); }

// RK4 needs the device relaxation rate k_max = mu0 |m_d| h_max / c resolved: k_max dt <= 0.25.
int stableStepsPerRev(const ConstantSpinSetup& s, double actuator_speed, int steps_per_rev) {
  const double k_max = stepOutSpeed(s.m_d_norm, fieldRange(s.m_a_norm, s.w_a, s.p).h_max, s.c);
  const double needed = std::ceil(2.0 * kPi * k_max / (0.25 * actuator_speed));
  return std::max(steps_per_rev, static_cast<int>(std::min(needed, 1e8)));
}

}  // namespace

// ch.4 sec. II-B (eq 18 dynamics: c dphi/dt = torque about w_h), mean force as in eq 22 / fig.3.
ConstantSpinResult simulateConstantSpin(const ConstantSpinSetup& s, double actuator_speed, int revolutions,
                                        int steps_per_rev, int average_revolutions, double initial_lag) {
  const Frame f = makeFrame(s);
  steps_per_rev = stableStepsPerRev(s, actuator_speed, steps_per_rev);
  const double dt = 2.0 * kPi / (actuator_speed * steps_per_rev);
  // State: (theta, phi). theta' = actuator_speed; phi' = ((m_d x B) . n) / c.
  auto rhs = [&](double, const Vec2& x) {
    const Vec3 b = dipoleFieldB(actuatorMoment(s, f, x(0)), s.p);
    const double tau = deviceMoment(s, f, x(1)).cross(b).dot(f.n);
    return Vec2(actuator_speed, tau / s.c);
  };
  double psi = fieldAngle(f, dipoleFieldH(actuatorMoment(s, f, 0.0), s.p));  // unwrapped field angle
  Vec2 x(0.0, psi - initial_lag);
  ConstantSpinResult r;
  r.final_lag = r.min_lag = r.max_lag = initial_lag;
  const int n = revolutions * steps_per_rev;
  const int n_avg_start = (revolutions - std::min(average_revolutions, revolutions)) * steps_per_rev;
  Vec3 f_sum = Vec3::Zero();
  double phi_start = 0.0;
  int n_avg = 0;
  for (int k = 0; k < n; ++k) {
    if (k >= n_avg_start) {  // rectangle rule over whole periods (spectrally accurate once periodic)
      if (k == n_avg_start) phi_start = x(1);
      f_sum += dipoleForce(actuatorMoment(s, f, x(0)), deviceMoment(s, f, x(1)), s.p);
      ++n_avg;
    }
    x = rk4Step(rhs, k * dt, x, dt);
    const double psi_new = fieldAngle(f, dipoleFieldH(actuatorMoment(s, f, x(0)), s.p));
    psi += wrapPi(psi_new - psi);
    const double lag = psi - x(1);
    r.min_lag = std::min(r.min_lag, lag);
    r.max_lag = std::max(r.max_lag, lag);
    if (std::abs(lag - initial_lag) > 2.0 * kPi) r.stepped_out = true;
    r.final_lag = lag;
  }
  if (n_avg > 0) {
    r.mean_force = f_sum / n_avg;
    r.mean_device_rate = (x(1) - phi_start) / (n_avg * dt);
  }
  return r;
}

namespace {

// Lag after one actuator revolution, with actuator angle as the independent variable:
// d lag / d theta = (|w_h|(theta) - mu0 |m_d| |h|(theta) / c sin(lag)) / |w_a|  (eqs 14, 17, 18).
double lagMap(const ConstantSpinSetup& s, const Frame& f, double speed, double lag0, int steps) {
  using Vec1 = Eigen::Matrix<double, 1, 1>;
  const Vec3 a = s.w_a.normalized();
  auto rhs = [&](double theta, const Vec1& x) {
    const Vec3 m = actuatorMoment(s, f, theta);
    const double h = fieldMagnitude(m, s.p);
    const double wh = fieldAngularSpeed(m, a, s.p, speed);
    return Vec1((wh - stepOutSpeed(s.m_d_norm, h, s.c) * std::sin(x(0))) / speed);
  };
  Vec1 x(lag0);
  const double d = 2.0 * kPi / steps;
  for (int k = 0; k < steps; ++k) x = rk4Step(rhs, k * d, x, d);
  return x(0);
}

// Synchronous iff the lifted circle map has a fixed point: min over lag0 of (P(lag0) - lag0) <= 0.
bool synchronous(const ConstantSpinSetup& s, const Frame& f, double speed, int steps) {
  steps = stableStepsPerRev(s, speed, steps);
  constexpr int kGrid = 24;
  double best = 1e300, best_x = 0.0;
  for (int i = 0; i < kGrid; ++i) {
    const double l0 = -kPi + 2.0 * kPi * i / kGrid;
    const double g = lagMap(s, f, speed, l0, steps) - l0;
    if (g <= 0.0) return true;
    if (g < best) best = g, best_x = l0;
  }
  // Golden-section refinement of the minimum around the best grid node.
  double lo = best_x - 2.0 * kPi / kGrid, hi = best_x + 2.0 * kPi / kGrid;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
  double g1 = lagMap(s, f, speed, x1, steps) - x1, g2 = lagMap(s, f, speed, x2, steps) - x2;
  for (int it = 0; it < 40; ++it) {
    if (g1 <= 0.0 || g2 <= 0.0) return true;
    if (g1 < g2) {
      hi = x2; x2 = x1; g2 = g1; x1 = hi - gr * (hi - lo); g1 = lagMap(s, f, speed, x1, steps) - x1;
    } else {
      lo = x1; x1 = x2; g1 = g2; x2 = lo + gr * (hi - lo); g2 = lagMap(s, f, speed, x2, steps) - x2;
    }
  }
  return std::min(g1, g2) <= 0.0;
}

}  // namespace

double constantSpinStepOutSpeed(const ConstantSpinSetup& s, double rel_tol, int steps_per_rev) {
  const Frame f = makeFrame(s);
  double lo = maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);  // eq 20: always synchronous
  double hi = 2.0 * lo;
  while (synchronous(s, f, hi, steps_per_rev)) lo = hi, hi *= 2.0;
  while (hi - lo > rel_tol * lo) {
    const double mid = 0.5 * (lo + hi);
    (synchronous(s, f, mid, steps_per_rev) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace rotamag::magnet
