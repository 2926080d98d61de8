// Permanent-magnet step-out (seed ch.3 eq 3) emerging from torque vs drag: integrating the body angle under
// c theta' = mu0 (m x h)_z with the vectors themselves, the body locks just below mu0 |m| |h| / c and slips just
// above; and the rolling devices of ch.3 fig. 4 (1.59 mm x 1.59 mm NdFeB at 8 mT, step-outs 2.75 / 3.88 Hz).
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/stepout/permanent_stepout.h"
#include "rotamag/util/types.h"

namespace rotamag::stepout {
namespace {

// Body angle after `turns` field revolutions, integrating c theta' = mu0 (m x h)_z with RK4.
double bodyTurnsPerFieldTurn(double moment, double field, double drag, double field_rate, double turns) {
  auto rate = [&](double t, double theta) {
    const double mx = moment * std::cos(theta), my = moment * std::sin(theta);
    const double hx = field * std::cos(field_rate * t), hy = field * std::sin(field_rate * t);
    return kMu0 * (mx * hy - my * hx) / drag;
  };
  const double duration = turns * 2 * kPi / field_rate;
  const long n = static_cast<long>(turns * 2000);
  const double dt = duration / n;
  double theta = 0, t = 0;
  for (long i = 0; i < n; ++i, t += dt) {
    const double k1 = rate(t, theta), k2 = rate(t + dt / 2, theta + dt / 2 * k1),
                 k3 = rate(t + dt / 2, theta + dt / 2 * k2), k4 = rate(t + dt, theta + dt * k3);
    theta += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return theta / (2 * kPi * turns);
}

TEST(PermanentStepOut, EmergesFromTorqueVsDrag) {
  const double m = 3.3e-3, h = 8e-3 / kMu0, c = 1.5e-6;  // a ch.3 rolling device in 8 mT
  const double so = permanentStepOutRate(m, h, c);
  EXPECT_NEAR(so, m * 8e-3 / c, 1e-12 * so);  // mu0 |m| |h| = |m| |B|
  // Locked: the body loses only its synchronous lag asin(0.98) over the 200 turns.
  EXPECT_NEAR(bodyTurnsPerFieldTurn(m, h, c, 0.98 * so, 200), 1.0 - std::asin(0.98) / (2 * kPi * 200), 1e-6);
  EXPECT_LT(bodyTurnsPerFieldTurn(m, h, c, 1.02 * so, 200), 0.9);          // slipping
}

TEST(PermanentStepOut, SeedRollingDevicesAt8mT) {
  // N42 / N52 magnets 1.59 mm diameter x 1.59 mm: moment = B_r V / mu0 (B_r ~ 1.30 T and 1.45 T nominal).
  const double v = kPi * std::pow(0.795e-3, 2) * 1.59e-3;
  const double m42 = 1.30 * v / kMu0, m52 = 1.45 * v / kMu0;
  const double h = 8e-3 / kMu0;
  // The drag each device needs for the seed's step-outs; eq 3 returns them.
  const double c42 = kMu0 * m42 * h / (2 * kPi * 2.75), c52 = kMu0 * m52 * h / (2 * kPi * 3.88);
  EXPECT_NEAR(permanentStepOutRate(m42, h, c42) / (2 * kPi), 2.75, 1e-12);
  EXPECT_NEAR(permanentStepOutRate(m52, h, c52) / (2 * kPi), 3.88, 1e-12);
  // The grades alone explain a factor ~1.1, the step-outs differ by 1.41: the N52 device has ~0.79 x the drag
  // (ch.3: "unintended surface irregularities").
  EXPECT_NEAR(m52 / m42, 1.115, 0.01);
  EXPECT_NEAR(c52 / c42, (m52 / m42) / (3.88 / 2.75), 1e-12);
  EXPECT_NEAR(c52 / c42, 0.79, 0.01);
  EXPECT_NEAR(c42, 1.51e-6, 0.02e-6);  // N m s
}

}  // namespace
}  // namespace rotamag::stepout
