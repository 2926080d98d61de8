// Between devices (issue 10): the dipole-dipole force and torque the plant applies, checked against finite
// differences of the interaction energy U = -m_b . B_a(p_b - p_a) written out here independently; Newton's third
// law and the balance of angular momentum; and contact: two devices pulled together touch and never overlap.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_util.h"

namespace rotamag::plant {
namespace {

// Point-dipole field, written out (not the library's): B = mu0 / (4 pi r^3) (3 (m . r^) r^ - m).
Vec3 dipoleB(const Vec3& m, const Vec3& r) {
  const double d = r.norm();
  const Vec3 u = r / d;
  return kMu0 / (4.0 * kPi * d * d * d) * (3.0 * m.dot(u) * u - m);
}
double energy(const Vec3& m_a, const Vec3& p_a, const Vec3& m_b, const Vec3& p_b) {
  return -m_b.dot(dipoleB(m_a, p_b - p_a));
}

// Two rolling devices of plant_rolling_pair.yaml in free fluid (no container), coils off, at the given poses.
PlantConfig pair(const Vec3& pa, const Vec3& axis_a, double roll_a, const Vec3& pb, const Vec3& axis_b,
                 double roll_b, bool magnetic = true) {
  PlantConfig cfg = loadPlantConfig(configPath("plant_rolling_pair.yaml"));
  cfg.container.present = false;
  cfg.interaction.magnetic = magnetic;
  cfg.devices[0].initial_position = pa;
  cfg.devices[0].initial_axis = axis_a.normalized();
  cfg.devices[0].initial_roll = roll_a;
  cfg.devices[1].initial_position = pb;
  cfg.devices[1].initial_axis = axis_b.normalized();
  cfg.devices[1].initial_roll = roll_b;
  return cfg;
}

TEST(DeviceInteraction, DipoleForceAndTorqueAreTheEnergysGradients) {
  const Vec3 pa(0.001, -0.002, 0.003), pb(0.004, 0.0015, 0.0045);  // 5.2 mm apart, oblique
  const PlantModel model(pair(pa, Vec3(0.3, 1.0, -0.2), 0.7, pb, Vec3(-0.5, 0.2, 1.0), -1.9));
  PlantWorkspace ws = model.makeWorkspace();
  std::vector<double> y(static_cast<std::size_t>(model.stateSize())), yd(y.size());
  model.initialState(y.data());
  model.derivative(0.0, y.data(), PlantInputs{}, ws, yd.data());
  const auto moment = [&](int k) {
    const double* s = y.data() + PlantModel::deviceOffset(k);
    return Vec3(Quat(s[3], s[4], s[5], s[6]).normalized() * model.device(k).dynamics().dipole);
  };
  const Vec3 ma = moment(0), mb = moment(1);
  // The magnets sit at the bodies' origins (rolling_cylinder), so the magnet positions are pa, pb.
  ASSERT_LT((ws.devices[1].magnet_position - pb).norm(), 1e-15);
  const DeviceOutputs& b = ws.devices[1];
  const DeviceOutputs& a = ws.devices[0];
  // Force on b: -grad_{p_b} U (central differences, h = 1e-7 m: truncation ~ (h/r)^2 = 4e-10).
  const double h = 1e-7;
  Vec3 f_fd, tau_fd;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = Vec3::Unit(i) * h;
    f_fd[i] = -(energy(ma, pa, mb, pb + e) - energy(ma, pa, mb, pb - e)) / (2.0 * h);
    // Torque on b about axis i: -dU/dtheta for m_b rotated by theta about e_i.
    const double th = 1e-6;
    const Vec3 mp = Eigen::AngleAxisd(th, Vec3::Unit(i)) * mb, mm = Eigen::AngleAxisd(-th, Vec3::Unit(i)) * mb;
    tau_fd[i] = -(energy(ma, pa, mp, pb) - energy(ma, pa, mm, pb)) / (2.0 * th);
  }
  EXPECT_LT((b.magnetic_force - f_fd).norm(), 1e-6 * f_fd.norm()) << b.magnetic_force.transpose() << " vs "
                                                                   << f_fd.transpose();
  EXPECT_LT((b.magnetic_torque - tau_fd).norm(), 1e-6 * tau_fd.norm()) << b.magnetic_torque.transpose() << " vs "
                                                                       << tau_fd.transpose();
  // Newton's third law, and no net angular momentum from an internal interaction.
  EXPECT_LT((a.magnetic_force + b.magnetic_force).norm(), 1e-9 * f_fd.norm());
  const Vec3 total = a.magnetic_torque + b.magnetic_torque + pa.cross(a.magnetic_force) + pb.cross(b.magnetic_force);
  EXPECT_LT(total.norm(), 1e-9 * tau_fd.norm());
  // At 5 mm the neighbour's field is a few uT: the interaction is real, and switched off it is gone.
  EXPECT_GT(f_fd.norm(), 1e-6);
  const PlantModel off(pair(pa, Vec3(0.3, 1.0, -0.2), 0.7, pb, Vec3(-0.5, 0.2, 1.0), -1.9, false));
  PlantWorkspace ws_off = off.makeWorkspace();
  off.derivative(0.0, y.data(), PlantInputs{}, ws_off, yd.data());
  EXPECT_EQ(ws_off.devices[1].magnetic_force.norm(), 0.0);
  EXPECT_EQ(ws_off.devices[1].magnetic_torque.norm(), 0.0);
}

// Pushed together by the field: the N52 device rolls faster than the N42 above both step-outs (seed fig.5(b),
// 7 Hz at 8 mT), so starting 0.15 mm behind it along the rolling direction it catches up and pushes it. Magnetic
// interaction off (it would snap them together at once): this isolates contact. They touch, never overlap (and
// part again: above step-out each device's speed swings over its slip cycle).
TEST(DeviceInteraction, DevicesPushedTogetherTouchButNeverOverlap) {
  PlantConfig cfg = loadPlantConfig(configPath("plant_rolling_pair.yaml"));
  const double a = 1.275e-3;
  cfg.interaction.magnetic = false;
  cfg.devices[0].initial_position = Vec3(0.0, 0.0, a);                    // N42 ahead
  cfg.devices[1].initial_position = Vec3(-(2.0 * a + 0.15e-3), 0.0, a);    // N52 behind
  const PlantModel model(cfg);
  PlantSimulator sim(model);
  const auto gap = [&] {
    const DeviceSnapshot d0 = sim.device(0), d1 = sim.device(1);
    return contact::capsuleGap(contact::placeHull(model.hull(0), d0.position, d0.orientation.toRotationMatrix()),
                               contact::placeHull(model.hull(1), d1.position, d1.orientation.toRotationMatrix()));
  };
  const Mat3 amp = model.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse();
  const double w = 2.0 * kPi * 7.0;
  const auto field = [&](double t, Vec3& b, Vec3& db) {
    b = 8e-3 * Vec3(std::sin(w * t), 0.0, std::cos(w * t));
    db = 8e-3 * w * Vec3(std::cos(w * t), 0.0, -std::sin(w * t));
  };
  const double gap0 = gap();
  double min_gap = gap0, max_push = 0.0;
  for (int k = 0; k < 4000; ++k) {
    testing::stepWithField(sim, amp, field);
    min_gap = std::min(min_gap, gap());
    max_push = std::max(max_push, -sim.device(1).outputs.contact_force.x());
  }
  EXPECT_NEAR(gap0, 0.15e-3, 1e-9);
  EXPECT_LT(min_gap, 2e-6);   // the faster one caught up (touching: within the contact band)
  EXPECT_GT(min_gap, -2e-6);  // and never passed through
  EXPECT_GT(max_push, 1e-6);  // pushing the slower one by contact ([N]; they part again in the slip cycles)
  EXPECT_EQ(sim.integratorFailures(), 0);
}

}  // namespace
}  // namespace rotamag::plant
