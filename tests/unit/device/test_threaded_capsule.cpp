// type threaded_capsule (seed ch.4 fig.4(d)): the device-file keys; the thread's resistance matrix against the
// anisotropic wall friction integrated independently; the no-slip limit (pitch / 2 pi per radian) and the slip of the
// shipped file at the fig.6(a) setting; step-out emerging from the axial torque against the drag in a uniform rotating
// field (ch.4 eq 18 and the asynchronous mean rate of the 1-DOF phase equation); contact, lift-off, alignment with the
// lumen and the power balance (the wall only dissipates).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "rotamag/config/device_file.h"
#include "rotamag/device/device_types.h"
#include "rotamag/device/threaded_capsule.h"

namespace rotamag::device {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

using Vec2 = Eigen::Vector2d;
const Vec3 kGravity(0, 0, -kStandardGravity);
constexpr double kBore = 11.1e-3;

DeviceDescription shippedCapsule() { return loadDeviceFile(configPath("devices/threaded_capsule.yaml")); }

// The straight lumen of fig.6 (along y); the capsule resting on its bottom with x_b = +y.
Lumen straightLumen() { return Lumen::polyline({Vec3(0, 0.15, 0), Vec3(0, -0.15, 0)}, kBore); }
Mat3 alongY() { return Quat::FromTwoVectors(Vec3::UnitX(), Vec3::UnitY()).toRotationMatrix(); }

BodyLoads restingLoads(const ThreadedCapsuleModel& m, const Vec3& torque, const Vec3& extra_force = Vec3::Zero()) {
  BodyLoads l;
  l.R = alongY();
  l.position = Vec3(0, 0, -m.allowedOffset(kBore));
  l.force = m.net_weight + extra_force;
  l.torque = torque;
  return l;
}

TEST(ThreadedCapsule, ShippedFileReadsTheSeedThreadAndMagnet) {
  const DeviceDescription d = shippedCapsule();
  EXPECT_EQ(d.type, DeviceType::kThreadedCapsule);
  EXPECT_EQ(d.device_id, "capsule1");
  EXPECT_DOUBLE_EQ(d.thread_pitch, 7e-3);   // seed fig.4(d)
  EXPECT_DOUBLE_EQ(d.thread_depth, 1.5e-3);
  EXPECT_EQ(d.thread_handedness, 1);
  EXPECT_NEAR(d.moment, 1.45 * std::pow(6.35e-3, 3) / kMu0, 0.001);  // 6.35 mm cube N52: Br V / mu0
  EXPECT_LT(0.5 * d.capsule_diameter, kBore);                         // fits the 22.2 mm lumen
  EXPECT_NEAR(d.dipole_direction.dot(Vec3::UnitX()), 0.0, 1e-12);      // perpendicular to the axis
  EXPECT_EQ(makeDeviceModel(d, DeviceEnvironment{})->type(), DeviceType::kThreadedCapsule);
}

TEST(ThreadedCapsule, CameraAppearanceIsTheCapsuleBodyWithItsThread) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  const CameraAppearance a = m.appearance();
  EXPECT_DOUBLE_EQ(a.body_radius, 10e-3 - 1.5e-3);  // the root
  EXPECT_DOUBLE_EQ(a.body_length, 35e-3);
  EXPECT_DOUBLE_EQ(a.pitch, 7e-3);
  EXPECT_NEAR(a.turns, (35e-3 - 2 * 8.5e-3) / 7e-3, 1e-12);  // over the cylindrical part
  EXPECT_NEAR(a.helix_radius + a.filament_radius, 10e-3, 1e-15);  // the crest
  EXPECT_NEAR(a.helix_radius - a.filament_radius, 8.5e-3, 1e-15);  // the root
  EXPECT_EQ(a.head_radius, 0.0);
}

TEST(ThreadedCapsule, FileErrorsNameTheKey) {
  const std::string base =
      "type: threaded_capsule\ndevice_id: c1\ncapsule: {length: 0.035, diameter: 0.02}\n"
      "thread: {pitch: 0.007, depth: 0.0015}\nmagnet: {direction: [0, 0, 1], moment: 0.296}\nmass: 0.006\n";
  const std::string fr = "friction: {rotational_drag: 1.2e-5, thread_anisotropy: 0.1}\n";
  EXPECT_NO_THROW(loadDeviceFile(writeTemp("cap_ok.yaml", base + fr)));
  EXPECT_NE(errorOf([&] { loadDeviceFile(writeTemp("cap1.yaml", base + fr + "helix: {}\n")); }).find("helix"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadDeviceFile(writeTemp("cap2.yaml", base)); }).find("friction"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              loadDeviceFile(writeTemp("cap3.yaml", base + "friction: {rotational_drag: 1e-5, thread_anisotropy: 1.5}\n"));
            }).find("friction.thread_anisotropy"),
            std::string::npos);
  std::string along = base;
  along.replace(along.find("[0, 0, 1]"), 9, "[1, 0, 0]");
  EXPECT_NE(errorOf([&] { loadDeviceFile(writeTemp("cap4.yaml", along + fr)); }).find("magnet.direction"),
            std::string::npos);
  std::string hand = base;
  hand.replace(hand.find("depth: 0.0015}"), 14, "depth: 0.0015, handedness: up}");
  EXPECT_NE(errorOf([&] { loadDeviceFile(writeTemp("cap5.yaml", hand + fr)); }).find("thread.handedness"),
            std::string::npos);
}

// The wall friction on the thread crest written out: at the contact the surface moves at u = v a + omega R e_theta;
// the thread runs along h = cos(alpha) e_theta + sin(alpha) a (right-handed), friction -k_par (u.h) h - k_perp (u.n) n
// across it (n = -sin e_theta + cos a); plus -a_b v along the axis. Returns (axial force, axial torque) of the wall.
Vec2 wallReaction(const ThreadedCapsuleModel& m, double v, double w) {
  const double al = m.lead_angle, R = m.crest_radius;
  const Vec2 a(1, 0), et(0, 1);  // (axial, circumferential) components
  const Vec2 h = std::cos(al) * et + std::sin(al) * a, n = -std::sin(al) * et + std::cos(al) * a;
  const Vec2 u = v * a + w * R * et;
  const double k_par = m.spec.thread_anisotropy * m.k_perp;
  const Vec2 f = -k_par * u.dot(h) * h - m.k_perp * u.dot(n) * n - m.spec.axial_drag * v * a;
  return Vec2(f.dot(a), R * f.dot(et));
}

TEST(ThreadedCapsule, ResistanceMatrixIsTheThreadsFrictionAndItsSchurComplementIsTheFilesDrag) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  for (const Vec2& vw : {Vec2(1e-3, 0), Vec2(0, 2.0), Vec2(-3e-3, 5.0)}) {
    const Vec2 f = wallReaction(m, vw[0], vw[1]);
    EXPECT_NEAR(-f[0], m.a_axial * vw[0] + m.b_coupling * vw[1], 1e-12);
    EXPECT_NEAR(-f[1], m.b_coupling * vw[0] + m.c_spin * vw[1], 1e-14);
  }
  EXPECT_NEAR(m.c_drag, m.spec.rotational_drag, 1e-12 * m.spec.rotational_drag);
  EXPECT_NEAR(std::tan(m.lead_angle), 7e-3 / (2 * kPi * 10e-3), 1e-15);
}

TEST(ThreadedCapsule, NoSlipLimitAdvancesOnePitchPerTurnAndHandednessReverses) {
  DeviceDescription d = shippedCapsule();
  d.axial_drag = 0.0;
  d.thread_anisotropy = 1e-7;  // friction along the thread vanishing against that across it
  const ThreadedCapsuleModel right = ThreadedCapsuleModel::make(d, kGravity);
  EXPECT_NEAR(right.advancePerRadian(), 7e-3 / (2 * kPi), 1e-6 * 7e-3 / (2 * kPi));
  d.thread_handedness = -1;
  const ThreadedCapsuleModel left = ThreadedCapsuleModel::make(d, kGravity);
  EXPECT_NEAR(left.advancePerRadian(), -right.advancePerRadian(), 1e-15);
}

TEST(ThreadedCapsule, ShippedFileSlipsToTheSeedsRadialSpeedAtFiveRadPerSecond) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  const double no_slip = 7e-3 * 5.0 / (2 * kPi);  // 5.57 mm/s
  const double v = m.advancePerRadian() * 5.0;
  std::printf("[capsule] free advance at 5 rad/s: %.3f mm/s (no slip %.3f mm/s, seed fig.6(a) 3.4 mm/s)\n",
              v * 1e3, no_slip * 1e3);
  EXPECT_GE(v, 2e-3);
  EXPECT_LE(v, no_slip);
  EXPECT_NEAR(v, 3.4e-3, 0.05e-3);  // the calibration of thread_anisotropy and axial_drag (docs/physics.md)
  // The planner-side inverse: spin about the velocity (right-handed), at v / (advance per radian).
  const FieldRotation f = m.fieldRotationFor(Vec3(0, -3.4e-3, 0));
  EXPECT_LT((f.axis - Vec3(0, -1, 0)).norm(), 1e-12);
  EXPECT_NEAR(f.omega, 3.4e-3 / m.advancePerRadian(), 1e-12);
}

TEST(ThreadedCapsule, RestsOnTheBottomPressedByItsWeightAndLiftsOffWhenPulledHarder) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  const Lumen lumen = straightLumen();
  Vec3 v, w;
  double n = -1;
  BodyLoads l = restingLoads(m, Vec3::Zero());
  m.worldTwist(l, lumen, v, w, &n);
  EXPECT_TRUE(m.onLumenWall(l, lumen));
  EXPECT_NEAR(n, m.mass * kStandardGravity, 1e-12);
  EXPECT_NEAR(m.loadFactor(n), 1.0, 1e-12);
  EXPECT_LT(v.norm(), 1e-15);
  EXPECT_LT(w.norm(), 1e-12);
  // A magnetic pull upwards of twice the weight: off the wall, moving up across the bore.
  l = restingLoads(m, Vec3::Zero(), Vec3(0, 0, 2 * m.mass * kStandardGravity));
  m.worldTwist(l, lumen, v, w, &n);
  EXPECT_FALSE(m.onLumenWall(l, lumen));
  EXPECT_EQ(n, 0.0);
  EXPECT_GT(v.z(), 0.0);
  EXPECT_NEAR(v.z(), m.mass * kStandardGravity / (m.loadFactor(0.0) * m.a_axial), 1e-12);
  // Sideways load on the wall: slides round the bore (circumferentially), not into the wall.
  l = restingLoads(m, Vec3::Zero(), Vec3(0.01, 0, 0));
  m.worldTwist(l, lumen, v, w, &n);
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
  EXPECT_GT(v.x(), 0.0);
}

TEST(ThreadedCapsule, AxisIsPulledOntoTheLumenTangent) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  BodyLoads l = restingLoads(m, Vec3::Zero());
  const double tilt = 0.02;  // yawed about z
  l.R = Eigen::AngleAxisd(tilt, Vec3::UnitZ()).toRotationMatrix() * alongY();
  Vec3 v, w;
  m.worldTwist(l, straightLumen(), v, w);
  // omega = lambda x_b x t: turns x_b back onto +y at rate lambda sin(tilt).
  EXPECT_NEAR(w.z(), -ThreadedCapsuleModel::kAlignmentRelaxation * std::sin(tilt), 1e-12);
}

TEST(ThreadedCapsule, WallOnlyDissipates) {
  // The power of the loads, F.v + tau.omega, is what the wall's friction dissipates: >= 0 for any loads on the wall
  // (no penetration correction: the capsule sits exactly on the tube).
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  std::srand(7);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int k = 0; k < 200; ++k) {
    const Vec3 tau = 2e-4 * Vec3(rnd(), rnd(), rnd());
    const Vec3 f = 5e-3 * Vec3(rnd(), rnd(), 0.5 * rnd());
    BodyLoads l = restingLoads(m, tau, f);
    Vec3 v, w;
    double n = 0;
    m.worldTwist(l, straightLumen(), v, w, &n);
    const double power = l.force.dot(v) + l.torque.dot(w);
    EXPECT_GE(power, -1e-15) << k;
    if (n > 0) {  // on the wall: the quadratic form of the friction, f_N [v w] M [v w]^T + A |v_slide|^2
      const Vec3 a = l.R.col(0);
      const double va = v.dot(a), wa = w.dot(a), fN = m.loadFactor(n);
      const Vec3 vs = v - va * a;
      const double form = fN * (m.a_axial * va * va + 2 * m.b_coupling * va * wa + m.c_spin * wa * wa) +
                          fN * m.a_axial * vs.squaredNorm();
      EXPECT_NEAR(power, form, 1e-9 * std::max(form, 1e-12)) << k;
    }
  }
}

// Spin angle of the capsule about its axis driven by a uniform field of magnitude B rotating about -y at omega_f
// (the axial torque (m x B).x_b against the thread's friction), fixed-step RK4 of the model's own spin rate.
double meanSpinRate(const ThreadedCapsuleModel& m, double b, double omega_f, double t_end) {
  const Lumen lumen = straightLumen();
  auto rate = [&](double t, double phi) {
    BodyLoads l;
    l.R = alongY() * Eigen::AngleAxisd(phi, Vec3::UnitX()).toRotationMatrix();  // spin about x_b = +y
    l.position = Vec3(0, 0, -m.allowedOffset(kBore));
    // B turns about -y: B = b (cos, 0, ...) in the xz-plane, angle -omega_f t about +y from +z.
    const Mat3 Rf = Eigen::AngleAxisd(-omega_f * t, Vec3::UnitY()).toRotationMatrix();
    const Vec3 B = b * (Rf * Vec3::UnitZ());
    l.force = m.net_weight;
    l.torque = (l.R * m.dipole).cross(B);
    Vec3 v, w;
    m.worldTwist(l, lumen, v, w);
    return w.dot(l.R.col(0));
  };
  const double h = 2e-4;
  double t = 0, phi = 0, phi_half = 0, t_half = 0;
  // The lag (field angle - spin angle, both about -y) crosses multiples of 2 pi once per slip cycle: the mean spin
  // rate over whole slip cycles is omega_f - 2 pi / (slip period), exact whatever the window.
  int crossings = 0;
  double t_first = 0, t_last = 0;
  double turn = 1.0;
  const int n = static_cast<int>(t_end / h);
  for (int k = 0; k < n; ++k) {
    const double k1 = rate(t, phi), k2 = rate(t + h / 2, phi + h / 2 * k1), k3 = rate(t + h / 2, phi + h / 2 * k2),
                 k4 = rate(t + h, phi + h * k3);
    phi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
    if (k == n / 2) {
      phi_half = phi;
      t_half = t;
    }
    const double lag = omega_f * t + phi;
    while (lag >= 2 * kPi * turn) {
      if (k > n / 4) {
        if (crossings == 0) t_first = t;
        t_last = t;
        ++crossings;
      }
      turn += 1.0;
    }
  }
  if (crossings >= 3) return omega_f - 2 * kPi * (crossings - 1) / (t_last - t_first);
  return -(phi - phi_half) / (t - t_half);  // synchronous: constant lag, rate about -y
}

TEST(ThreadedCapsule, StepOutEmergesAtTheTorqueDragBalanceOfEq18) {
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  const double b = 1e-3;                       // [T]
  const double w_so = m.dipole.norm() * b / m.c_drag;  // seed ch.4 eq 18: 24.7 rad/s
  EXPECT_NEAR(m.stepOutRate(b), w_so, 1e-12);
  // Synchronous below: the spin follows the field.
  for (double r : {0.5, 0.95}) EXPECT_NEAR(meanSpinRate(m, b, r * w_so, 6.0), r * w_so, 2e-3 * w_so) << r;
  // Above: it slips behind at the mean rate of the 1-DOF phase equation c dphi/dt = m B sin(lag),
  // omega_f - sqrt(omega_f^2 - omega_so^2) (the axial force is zero here, so the thread's coupling enters only
  // through c = C - B^2/A).
  for (double r : {1.1, 1.5, 3.0}) {
    const double wf = r * w_so, expected = wf - std::sqrt(wf * wf - w_so * w_so);
    const double got = meanSpinRate(m, b, wf, 8.0);
    std::printf("[capsule] field %.2f omega_so: mean spin %.3f rad/s (1-DOF %.3f)\n", r, got, expected);
    EXPECT_NEAR(got, expected, 0.005 * expected) << r;
    EXPECT_LT(got, 0.7 * wf);
  }
}


TEST(ThreadedCapsule, FollowsACurvedLumenOnTheWallWithItsAxisOnTheTangent) {
  // A horizontal quarter circle of 200 mm (the fig.8 config's arc); the capsule on its bottom, spun by an axial couple
  // c omega0 (a synchronous drive's mean torque) under its weight; RK4 of the model's world twist for position and
  // orientation. It must stay on the bottom of the bore, keep its axis on the tangent (the relaxation lags by
  // (v/rho)/100 s^-1), and advance the thread's advance per radian times its spin.
  const ThreadedCapsuleModel m = ThreadedCapsuleModel::make(shippedCapsule(), kGravity);
  const Lumen lumen = Lumen::arc(Vec3(-0.2, 0, 0), 0.2, Vec3::UnitZ(), Vec3::UnitX(), kPi / 2, kBore);
  const double omega0 = 50.0, tau0 = m.c_drag * omega0, h = 1e-3;
  Vec3 p(0, 0, -m.allowedOffset(kBore));
  Quat q = Quat::FromTwoVectors(Vec3::UnitX(), Vec3::UnitY());
  auto rates = [&](const Vec3& pos, const Quat& qq, Vec3& v, Vec3& w) {
    BodyLoads l;
    l.R = qq.normalized().toRotationMatrix();
    l.position = pos;
    l.force = m.net_weight;
    l.torque = tau0 * l.R.col(0);
    m.worldTwist(l, lumen, v, w);
  };
  auto qdot = [](const Quat& qq, const Vec3& w) {
    const Quat d = Quat(0, w.x(), w.y(), w.z()) * qq;
    return Eigen::Vector4d(0.5 * d.w(), 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
  };
  auto plus = [](const Quat& qq, const Eigen::Vector4d& d, double k) {
    return Quat(qq.w() + k * d[0], qq.x() + k * d[1], qq.y() + k * d[2], qq.z() + k * d[3]);
  };
  double spin = 0, worst_gap = 0, worst_dot = 1, worst_z = 0;
  for (int k = 0; k < 8000; ++k) {  // 8 s: ~270 mm of the 314 mm arc
    Vec3 v1, w1, v2, w2, v3, w3, v4, w4;
    rates(p, q, v1, w1);
    rates(p + h / 2 * v1, plus(q, qdot(q, w1), h / 2), v2, w2);
    rates(p + h / 2 * v2, plus(q, qdot(q, w2), h / 2), v3, w3);
    rates(p + h * v3, plus(q, qdot(q, w3), h), v4, w4);
    const Vec3 axis = q.toRotationMatrix().col(0);
    spin += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4).dot(axis);
    const Eigen::Vector4d dq = (qdot(q, w1) + 2 * qdot(plus(q, qdot(q, w1), h / 2), w2) +
                                2 * qdot(plus(q, qdot(q, w2), h / 2), w3) + qdot(plus(q, qdot(q, w3), h), w4)) / 6;
    p += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    q = plus(q, dq, h).normalized();
    const LumenPoint lp = lumen.closest(p);
    worst_gap = std::max(worst_gap, lp.distance - m.allowedOffset(kBore));
    worst_dot = std::min(worst_dot, std::abs(q.toRotationMatrix().col(0).dot(lp.tangent)));
    worst_z = std::max(worst_z, std::abs(p.z() + m.allowedOffset(kBore)));
  }
  const LumenPoint end = lumen.closest(p);
  std::printf("[capsule arc] s = %.2f mm after %.1f rad of spin (advance x spin = %.2f mm); worst gap %.2e m, axis "
              "misalignment %.2e rad\n",
              end.s * 1e3, spin, m.advancePerRadian() * spin * 1e3, worst_gap, std::acos(std::min(1.0, worst_dot)));
  EXPECT_GT(end.s, 0.2);                  // well along the arc
  EXPECT_LT(end.s, lumen.length());
  EXPECT_NEAR(end.s, m.advancePerRadian() * spin, 0.01 * end.s);
  EXPECT_NEAR(spin / 8.0, omega0, 0.01 * omega0);
  EXPECT_LT(worst_gap, 1e-7);             // never outside the allowed tube (the relaxation holds it to ~1 nm)
  EXPECT_LT(worst_z, 1e-7);               // on the bottom of the bore
  EXPECT_GT(worst_dot, std::cos(3e-3));   // (v / rho) / 100 s^-1 = 1.7 mrad
}

}  // namespace
}  // namespace rotamag::device
