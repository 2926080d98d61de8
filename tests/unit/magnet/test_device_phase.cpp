// Constant-spin device phase dynamics: ch.4 eq 22 (zero mean force with a stationary device; the
// integrated mean force decays above step-out, fig.3), and consistency with the ch.5 closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/magnet/device_phase.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/field_rotation.h"

namespace rotamag::magnet {
namespace {

ConstantSpinSetup setupAt(const Vec3& p) {
  ConstantSpinSetup s;
  s.p = p;
  s.w_a = Vec3::UnitX();
  s.m_a_norm = 12.7;
  s.m_d_norm = 0.25;
  s.c = 2e-5;
  return s;
}

double delta(const ConstantSpinSetup& s) {  // fig.3 normalisation 3 mu0 |m_d||m_a| / (4 pi |p|^4)
  return 3 * kMu0 * s.m_d_norm * s.m_a_norm / (4 * kPi * std::pow(s.p.norm(), 4));
}

TEST(DevicePhase, Eq22StationaryDeviceHasZeroMeanForce) {
  const Vec3 p(0.02, 0.07, -0.05), m_d = 0.25 * Vec3(0.3, -0.2, 0.9).normalized();
  const Vec3 u = Vec3::UnitX().unitOrthogonal(), v = Vec3::UnitX().cross(u);
  Vec3 sum = Vec3::Zero();
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * kPi * k / n;
    sum += dipoleForce(12.7 * (std::cos(th) * u + std::sin(th) * v), m_d, p);
  }
  EXPECT_LT(sum.norm() / n, 1e-15 * delta(setupAt(p)) + 1e-20);
}

TEST(DevicePhase, MeanForceDecaysAboveStepOut) {
  // Fig.3 positions: radial (1) and nearly axial (2). Integrate the device dynamics, average over whole
  // actuator revolutions after transients.
  for (const Vec3& p : {Vec3(0, 0.1, 0), Vec3(0.095, 0.031, 0)}) {
    const ConstantSpinSetup s = setupAt(p);
    const double wso = constantSpinStepOutSpeed(s, 1e-5);
    double prev = 1e300;
    for (double factor : {1.5, 3.0, 10.0, 30.0}) {
      const ConstantSpinResult r = simulateConstantSpin(s, factor * wso, 200, 256, 100);
      EXPECT_TRUE(r.stepped_out);
      const double fbar = r.mean_force.norm() / delta(s);
      EXPECT_LT(fbar, prev) << factor;
      prev = fbar;
      std::printf("  p = [%.3f %.3f %.3f]: w_a = %5.1f x step-out, |f̄|/delta = %.5f\n", p.x(), p.y(), p.z(),
                  factor, fbar);
    }
    EXPECT_LT(prev, 0.03);  // -> 0 (eq 22)
  }
}

TEST(DevicePhase, QuasiStaticSpinAttracts) {
  // Well below step-out the device follows the field (lag ≈ 0) and the mean force points toward the magnet.
  const ConstantSpinSetup s = setupAt(Vec3(0, 0, 0.1));
  const double w20 = maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);
  const ConstantSpinResult r = simulateConstantSpin(s, 0.01 * w20, 20, 256, 10);
  EXPECT_FALSE(r.stepped_out);
  EXPECT_LT(r.mean_force.dot(s.p.normalized()), -0.5 * delta(s));
  // Synchronous: the device turns once per actuator revolution (mean rate = actuator speed).
  EXPECT_NEAR(r.mean_device_rate, 0.01 * w20, 1e-6 * w20);
}

}  // namespace
}  // namespace rotamag::magnet
