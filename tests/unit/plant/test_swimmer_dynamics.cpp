// Swimmer motion in the plant: low-Reynolds mobility (seed ch.2 eq 35 inverted), magnetic torque and force from
// the exact coil field, weight less buoyancy, quaternion kinematics, integrated by CVODE.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <iostream>

#include "plant_test_util.h"

namespace rotamag::plant {
namespace {

using testing::rotatingAboutZ;
using testing::seedPlant;
using testing::stepWithField;

Mat3 ampPerTesla(const PlantModel& m) { return m.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse(); }

// Free sinking velocity from the blocks of eq 35 with tau = 0 (omega eliminated): the Schur complement
// (A - B C^-1 B^T)^-1 f. Computed here independently of the plant's 6x6 inverse.
Vec3 freeSinkingVelocityHelix(const ResistanceMatrices& r, const Vec3& f_h) {
  const Mat3 schur = r.A - r.B * r.C.inverse() * r.B.transpose();
  return schur.inverse() * f_h;
}

void checkSinking(const Vec3& axis) {
  const PlantModel model(seedPlant(axis));
  const device::HelicalSwimmerModel& d = model.swimmer(0);
  PlantSimulator sim(model);  // zero currents: no field at all
  const Vec3 p0 = sim.device(0).position;
  Vec3 integral = Vec3::Zero();
  Vec3 v_prev = sim.device(0).outputs.velocity;
  double max_rel = 0.0;
  for (int k = 0; k < 200; ++k) {
    sim.step();
    const DeviceSnapshot s = sim.device(0);
    const Mat3 R = s.orientation.toRotationMatrix();
    const Vec3 v_pred = R * freeSinkingVelocityHelix(d.resistance, R.transpose() * d.net_weight);
    max_rel = std::max(max_rel, (s.outputs.velocity - v_pred).norm() / v_pred.norm());
    integral += 0.5 * (v_prev + s.outputs.velocity) * model.config().integration.step;
    v_prev = s.outputs.velocity;
    EXPECT_LT(s.outputs.field.norm(), 1e-15);
  }
  EXPECT_LT(max_rel, 1e-9);  // the RHS is M^-1 [f; 0] in the helix frame at every instant
  // The trajectory is the integral of that velocity (tolerances 1e-10 m).
  EXPECT_LT((sim.device(0).position - p0 - integral).norm(), 1e-8);

  // The seed's sec.4.3 sinking experiments held omega = 0 with a static field: v = A^-1 f. The free swimmer
  // also turns (B couples force into rotation), so it sinks differently; report both.
  const Mat3 R0 = PlantModel::initialOrientation(axis, 0.0).toRotationMatrix();
  const Vec3 f_h = R0.transpose() * d.net_weight;
  const Vec3 v_held = R0 * (d.resistance.A.inverse() * f_h);
  const Vec3 v_free = R0 * freeSinkingVelocityHelix(d.resistance, f_h);
  std::cout << "axis " << axis.transpose() << ": sinking free " << v_free.transpose() << " m/s, held (A^-1 f) "
            << v_held.transpose() << " m/s\n";
  // Both sink, and with omega free the swimmer cannot sink slower than with omega held (less dissipation
  // per unit force: the Schur complement is <= A).
  EXPECT_LT(v_free.z(), 0.0);
  EXPECT_LE(v_free.dot(d.net_weight), v_free.norm() * d.net_weight.norm());
  EXPECT_GE(v_free.dot(d.net_weight), v_held.dot(d.net_weight) * (1 - 1e-12));
}

TEST(SwimmerDynamics, SinksAtTheMobilityVelocityAxisVertical) { checkSinking(Vec3::UnitZ()); }
TEST(SwimmerDynamics, SinksAtTheMobilityVelocityAxisHorizontal) { checkSinking(Vec3::UnitX()); }

// Vertical axis; the field rotating about z at Omega. Returns the mean spin rate of the dipole about z and the
// mean velocity over [settle, settle + window].
struct SpinResult {
  double spin_rate = 0;
  Vec3 velocity = Vec3::Zero();
  double max_q_error = 0;
  double max_tilt = 0;  // angle of x_h from z [rad]
};

SpinResult spinAboutZ(const PlantModel& model, double b0, double omega, double settle, double window) {
  PlantSimulator sim(model);
  const Mat3 a = ampPerTesla(model);
  const auto field = rotatingAboutZ(b0, omega);
  while (sim.time() < settle - 1e-9) stepWithField(sim, a, field);
  SpinResult r;
  auto dipoleAngle = [&](const DeviceSnapshot& s) {
    const Vec3 m = s.orientation * model.swimmer(0).dipole;
    return std::atan2(m.y(), m.x());
  };
  DeviceSnapshot s = sim.device(0);
  const Vec3 p0 = s.position;
  double unwrapped = 0, prev = dipoleAngle(s);
  const double t0 = sim.time();
  while (sim.time() < t0 + window - 1e-9) {
    stepWithField(sim, a, field);
    s = sim.device(0);
    const double ang = dipoleAngle(s);
    double d = ang - prev;
    while (d > kPi) d -= 2 * kPi;
    while (d < -kPi) d += 2 * kPi;
    unwrapped += d;
    prev = ang;
    r.max_q_error = std::max(r.max_q_error, sim.quaternionNormError(0));
    const Vec3 xh = s.orientation * Vec3::UnitX();
    r.max_tilt = std::max(r.max_tilt, std::acos(std::min(1.0, xh.z())));
  }
  r.spin_rate = unwrapped / (sim.time() - t0);
  r.velocity = (s.position - p0) / (sim.time() - t0);
  return r;
}

// Seed ch.2 eq 54, vertical case (eqs 46-47): rotating synchronously about x~ = z the swimmer moves along z
// at e11 Omega - d11 W, with d11, e11 the entries of D = A^-1 and E = -A^-1 B (eqs 40-41). Averaged over whole
// field periods (the slightly tilted helix wobbles at Omega).
TEST(SwimmerDynamics, RotatingFieldBelowStepOutGivesSynchronousSpinAndEq54Velocity) {
  const PlantModel model(seedPlant(Vec3::UnitZ()));
  const device::HelicalSwimmerModel& d = model.swimmer(0);
  const double b0 = 5e-3, omega = 20.0;
  ASSERT_LT(omega, 0.5 * d.stepOutRate(b0));
  const double period = 2 * kPi / omega;
  const SpinResult r = spinAboutZ(model, b0, omega, 10 * period, 6 * period);
  const HelicalMobility hm = d.helicalMobility();
  const double w = d.net_weight.norm();
  const double v_expected = hm.e11 * omega - hm.d11 * w;
  // Sec.4.3's shortcut (1/a11, -b11/a11) ignores the RFT a13: ~1.2 % off here, so it is only reported.
  const HelicalMobility hd = d.helicalMobilityDiagonal();
  const double v_shortcut = hd.e11 * omega - hd.d11 * w;
  std::cout << "Omega " << omega << " rad/s: spin " << r.spin_rate << " rad/s, v " << r.velocity.transpose()
            << " m/s, eq 54 " << v_expected << " m/s, with sec.4.3's shortcut " << v_shortcut << " m/s, max tilt "
            << r.max_tilt << " rad\n";
  EXPECT_NEAR(r.spin_rate, omega, 1e-3 * omega);
  EXPECT_NEAR(r.velocity.z(), v_expected, 0.01 * std::abs(v_expected));
  EXPECT_LT(std::hypot(r.velocity.x(), r.velocity.y()), 0.01 * std::abs(v_expected));
  EXPECT_LT(r.max_q_error, 1e-8);  // the quaternion stays unit

  // Faster rotation: faster along z, still eq 54.
  const double omega2 = 40.0;
  const SpinResult r2 = spinAboutZ(model, b0, omega2, 10 * 2 * kPi / omega2, 12 * 2 * kPi / omega2);
  const double v2 = hm.e11 * omega2 - hm.d11 * w;
  EXPECT_NEAR(r2.spin_rate, omega2, 1e-3 * omega2);
  EXPECT_NEAR(r2.velocity.z(), v2, 0.01 * std::abs(v2));
}

// Seed ch.3: above the step-out rate m|B|/c_eff the magnet can no longer follow; the mean spin drops below Omega.
TEST(SwimmerDynamics, AboveStepOutTheMeanSpinRateDropsBelowOmega) {
  const PlantModel model(seedPlant(Vec3::UnitZ()));
  const double b0 = 2e-3;
  const double omega_so = model.device(0).stepOutRate(b0);
  const double omega = 1.5 * omega_so;
  const SpinResult r = spinAboutZ(model, b0, omega, 0.5, 1.0);
  // One-axis Adler picture for reference: mean rate Omega - sqrt(Omega^2 - Omega_so^2).
  std::cout << "step-out " << omega_so << " rad/s; Omega " << omega << ": spin " << r.spin_rate
            << " rad/s (1-DOF: " << omega - std::sqrt(omega * omega - omega_so * omega_so) << ")\n";
  EXPECT_LT(r.spin_rate, 0.8 * omega);
  EXPECT_NEAR(r.spin_rate, omega - std::sqrt(omega * omega - omega_so * omega_so), 0.1 * r.spin_rate);
  EXPECT_LT(r.max_q_error, 1e-8);

  // And just below step-out it still follows.
  const SpinResult below = spinAboutZ(model, b0, 0.8 * omega_so, 0.5, 1.0);
  EXPECT_NEAR(below.spin_rate, 0.8 * omega_so, 2e-3 * omega_so);
}

// A static field turns the dipole onto the field (m x B = 0, stable branch). Density-matched fluid, so no weight
// torque competes with the magnet.
TEST(SwimmerDynamics, StaticFieldAlignsTheDipole) {
  PlantConfig cfg = seedPlant(Vec3(1, 0, 0));
  cfg.fluid.density = cfg.devices[0].spec.mass / cfg.devices[0].spec.volume;
  const PlantModel model(cfg);
  PlantSimulator sim(model);
  const Vec3 b = 5e-3 * Vec3(1, 1, 1).normalized();
  const Vec3 m0 = sim.device(0).orientation * model.swimmer(0).dipole;
  ASSERT_GT(std::acos(m0.normalized().dot(b.normalized())), 0.5);  // starts well off the field
  sim.setCommand(ampPerTesla(model) * b, Vec3::Zero(), true);
  for (int k = 0; k < 3000; ++k) sim.step();
  const DeviceSnapshot s = sim.device(0);
  const Vec3 m = s.orientation * model.swimmer(0).dipole;
  const double angle = std::acos(std::min(1.0, m.normalized().dot(s.outputs.field.normalized())));
  std::cout << "final dipole-field angle " << angle * 180 / kPi << " deg\n";
  EXPECT_LT(angle * 180.0 / kPi, 0.1);
  EXPECT_LT(sim.quaternionNormError(0), 1e-8);
}

// The outputs obey eq 40 with the loads the plant applied: v_h = A^-1 (f_h - B omega_h), f = F_mag + weight.
TEST(SwimmerDynamics, GroundTruthSatisfiesEq40WithTheAppliedLoads) {
  const PlantModel model(seedPlant(Vec3(1, 0, 1)));
  const device::HelicalSwimmerModel& d = model.swimmer(0);
  PlantSimulator sim(model);
  const Mat3 a = ampPerTesla(model);
  const auto field = rotatingAboutZ(4e-3, 15.0);
  for (int k = 0; k < 300; ++k) stepWithField(sim, a, field);
  const DeviceSnapshot s = sim.device(0);
  const Mat3 R = s.orientation.toRotationMatrix();
  const Vec3 f_h = R.transpose() * (s.outputs.magnetic_force + d.net_weight);
  const Vec3 w_h = R.transpose() * s.outputs.angular_velocity;
  const Vec3 v_h = d.resistance.A.inverse() * (f_h - d.resistance.B * w_h);
  EXPECT_LT((R * v_h - s.outputs.velocity).norm(), 1e-9 * s.outputs.velocity.norm());
  // Torque balance about O_h (second row of eq 35): B^T v + C omega = m x B + k x F.
  const Vec3 tau_h = R.transpose() * (s.outputs.magnetic_torque +
                                      (R * d.magnet_offset).cross(s.outputs.magnetic_force));
  const Vec3 tau_fluid = d.resistance.B.transpose() * (R.transpose() * s.outputs.velocity) + d.resistance.C * w_h;
  EXPECT_LT((tau_fluid - tau_h).norm(), 1e-9 * tau_h.norm());
  // The magnet sits at the head: the field was evaluated at O_h + k.
  EXPECT_LT((s.outputs.magnet_position - (s.position + R * d.magnet_offset)).norm(), 1e-15);
  // Torque is m x B with the field at that point.
  const Vec3 m_w = R * d.dipole;
  EXPECT_LT((s.outputs.magnetic_torque - m_w.cross(s.outputs.field)).norm(), 1e-18);
}

// The force is the gradient of m . B of the exact loop field (seed: mu0 (m . grad) h for a curl-free field):
// check it against a central difference of m . B(p) computed from the coil model directly.
TEST(SwimmerDynamics, MagneticForceIsTheGradientOfMDotB) {
  const PlantModel model(seedPlant(Vec3(0, 1, 0)));
  PlantSimulator sim(model);
  const Vec3 currents(3.0, -2.0, 5.0);
  sim.setCommand(currents, Vec3::Zero(), true);
  const Vec3 p(0.004, -0.003, 0.006);
  sim.setDevicePose(0, p, PlantModel::initialOrientation(Vec3(0, 1, 1), 0.3));
  sim.advance(0.02);  // currents settle (loop 2 kHz)
  sim.setDevicePose(0, p, PlantModel::initialOrientation(Vec3(0, 1, 1), 0.3));
  const DeviceSnapshot s = sim.device(0);
  const Vec3 m_w = s.orientation * model.swimmer(0).dipole;
  const Vec3 pm = s.outputs.magnet_position;
  const Vec3 i = sim.currents();
  Vec3 f_fd;
  const double h = 1e-5;
  for (int j = 0; j < 3; ++j) {
    Vec3 dp = Vec3::Zero();
    dp[j] = h;
    f_fd[j] = (m_w.dot(model.coils().field(i, pm + dp).b) - m_w.dot(model.coils().field(i, pm - dp).b)) / (2 * h);
  }
  ASSERT_GT(f_fd.norm(), 0.0);
  EXPECT_LT((s.outputs.magnetic_force - f_fd).norm(), 1e-5 * f_fd.norm());
}

}  // namespace
}  // namespace rotamag::plant
