#include "rotamag/magnet/spin_law.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotamag/magnet/rk4.h"
#include "rotamag/magnetics/current_loop.h"  // rotamag::ellipticE (AGM)

namespace rotamag::magnet {

// ch.5 eq 3.
double spinLawRate(double k_hat, double theta) {
  const double c = std::cos(theta);
  const double s = 1.0 + 3.0 * c * c;
  return k_hat * s * std::sqrt(s);
}

// Period of eq 3: ∫ (4 cos^2 + sin^2)^(-3/2) = 4 E(1 - b^2/a^2) / (a b^2) with a = 2, b = 1.
double spinLawPeriodIntegral() { return 2.0 * rotamag::ellipticE(0.75); }

double spinLawPeriod(double k_hat) { return spinLawPeriodIntegral() / k_hat; }

double spinLawMeanFrequency(double k_hat) { return k_hat / spinLawPeriodIntegral(); }

// ch.5 eq 3.
double speedCoefficient(double m_d_norm, double m_a_norm, double distance, double c) {
  return kMu0 * m_d_norm * m_a_norm / (8.0 * kPi * distance * distance * distance * c);
}

// From ch.5 eq 1.
double spinLawFieldAngle(double theta) {
  const double s = std::sin(theta), c = std::cos(theta);
  return theta - std::atan(s * c / (1.0 + c * c));
}

// ch.5 text after eq 3.
double spinLawSteadyLag(double k_hat, double k) {
  if (k_hat > k) return std::numeric_limits<double>::quiet_NaN();
  return std::asin(k_hat / k);
}

// ch.5 eqs 1-3.
SpinLawLagResult simulateSpinLawLag(double k_hat, double k, double initial_lag, double duration, double dt) {
  using Vec2 = Eigen::Vector2d;
  auto rhs = [&](double, const Vec2& x) {
    const double c = std::cos(x(0));
    const double s = 1.0 + 3.0 * c * c;
    const double psi = spinLawFieldAngle(x(0));
    return Vec2(k_hat * s * std::sqrt(s), 2.0 * k * std::sqrt(s) * std::sin(psi - x(1)));
  };
  SpinLawLagResult r;
  r.final_lag = r.min_lag = r.max_lag = initial_lag;
  Vec2 x(0.0, -initial_lag);  // psi(0) = 0
  const long n = static_cast<long>(std::ceil(duration / dt));
  for (long i = 0; i < n; ++i) {
    x = rk4Step(rhs, i * dt, x, dt);
    const double lag = spinLawFieldAngle(x(0)) - x(1);
    r.min_lag = std::min(r.min_lag, lag);
    r.max_lag = std::max(r.max_lag, lag);
    if (std::abs(lag - initial_lag) > 2.0 * kPi) r.stepped_out = true;
    r.final_lag = lag;
  }
  r.actuator_revolutions = x(0) / (2.0 * kPi);
  return r;
}

}  // namespace rotamag::magnet
