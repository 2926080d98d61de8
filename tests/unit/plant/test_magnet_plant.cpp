// The magnet in the plant (issue 9): a rotating_dipole with `commanded: true` follows the magnet commands (pose held,
// spin angle interpolated at the commanded rate inside the RHS), and a rolling_sphere on the floor: the field,
// force and torque of a static magnet against seed ch.4 eqs 1, 3, 21 written out; rolling without slip at r omega
// under a slowly spinning magnet; step-out against the 1-DOF closed form (seed ch.4 eq 18).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "plant_test_util.h"
#include "rotamag/device/rolling_sphere.h"

namespace rotamag::plant {
namespace {

// Seed ch.4 eq 3 (B = mu0 h) and eq 21, written out.
Vec3 eq3B(const Vec3& m_a, const Vec3& p) {
  const Vec3 u = p.normalized();
  return kMu0 * (3.0 * u * u.transpose() - Mat3::Identity()) * m_a / (4.0 * kPi * std::pow(p.norm(), 3));
}
Vec3 eq21Force(const Vec3& m_a, const Vec3& m_d, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Mat3 Z = Mat3::Identity() - 5.0 * u * u.transpose();
  return 3.0 * kMu0 / (4.0 * kPi * std::pow(p.norm(), 4)) *
         (u * m_d.transpose() + m_d * u.transpose() + m_d.dot(u) * Z) * m_a;
}

constexpr double kR = 2e-3;        // sphere radius [m]
constexpr double kMd = 0.028;      // its dipole [A m^2]
constexpr double kMa = 12.6;       // actuator magnet [A m^2] (ch.5)
constexpr double kEta = 2.5;       // corn syrup (plant.yaml)

DeviceSpec sphereSpec() {
  DeviceSpec d;
  d.type = DeviceType::kRollingSphere;
  d.device_id = "sphere1";
  d.sphere_radius = kR;
  d.moment = kMd;
  d.dipole_direction = Vec3::UnitZ();
  d.volume = 4.0 / 3.0 * kPi * kR * kR * kR;
  d.mass = 5000.0 * d.volume;
  return d;
}

// The shipped plant with a floor at z = 0, one sphere resting on it at (x, y), and one rotating dipole.
PlantConfig magnetPlant(const Vec3& magnet_pos, const Quat& magnet_q, bool commanded, double roll = 0.0) {
  PlantConfig cfg = testing::seedPlant();
  cfg.cameras_file.clear();
  cfg.floor.present = true;
  cfg.floor.height = 0.0;
  cfg.container.present = false;  // the ch.4 rig's tank, not the seed's vial of plant.yaml
  cfg.devices[0].spec = sphereSpec();
  cfg.devices[0].initial_position = Vec3(0.0, 0.0, kR);
  cfg.devices[0].initial_axis = Vec3::UnitX();  // body frame = world at the start (rolled by `roll` about x)
  cfg.devices[0].initial_roll = roll;
  FieldSourceConfig f;
  f.kind = FieldSourceConfig::Kind::kRotatingDipole;
  f.magnet.moment = kMa;
  f.magnet.moment_direction = Vec3::UnitZ();
  f.magnet.spin_axis = Vec3::UnitX();
  f.state.position = magnet_pos;
  f.state.orientation = magnet_q;
  f.commanded = commanded;
  cfg.field_sources = {f};
  return cfg;
}

Vec3 magnetMoment(const Quat& q, double spin) {
  return kMa * (q * (Eigen::AngleAxisd(spin, Vec3::UnitX()) * Vec3::UnitZ()));
}

TEST(MagnetPlant, StaticMagnetBelowTheFloorMatchesEq3Eq21AndTheSphereRestsOnTheFloor) {
  const Quat q(Eigen::AngleAxisd(0.3, Vec3(1, 2, 0).normalized()));
  const Vec3 pa(0.012, -0.007, -0.09);  // below the floor, ~9 cm from the sphere
  const PlantModel model(magnetPlant(pa, q, false));
  std::vector<double> y(model.stateSize()), ydot(model.stateSize());
  model.initialState(y.data());
  PlantWorkspace ws = model.makeWorkspace();
  model.derivative(0.0, y.data(), PlantInputs{}, ws, ydot.data());
  const DeviceOutputs& o = ws.devices[0];

  const Vec3 c(0, 0, kR), p = c - pa, m_a = magnetMoment(q, 0.0), m_d = kMd * Vec3::UnitZ();
  const Vec3 B = eq3B(m_a, p), F = eq21Force(m_a, m_d, p), tau = m_d.cross(B);  // eqs 3, 21, 1
  const double eB = (o.field - B).norm() / B.norm(), eF = (o.magnetic_force - F).norm() / F.norm(),
               eT = (o.magnetic_torque - tau).norm() / tau.norm();
  std::printf("static magnet: |B| = %.4g T, |F| = %.4g N, |tau| = %.4g N m; relative residuals %.2g, %.2g, %.2g\n",
              B.norm(), F.norm(), tau.norm(), eB, eF, eT);
  EXPECT_LT(eB, 1e-12);
  EXPECT_LT(eF, 1e-12);
  EXPECT_LT(eT, 1e-12);

  // Pressed onto the floor (attracted downwards, plus its weight): it rolls, no vertical motion, and the motion is
  // the rolling solution of the loads: omega_t = (tau_t + r n x F_t) / (c_r + c_t r^2), v = r omega_t x n.
  EXPECT_TRUE(o.on_floor);
  EXPECT_EQ(ydot[PlantModel::deviceOffset(0) + 2], 0.0);
  const auto& s = dynamic_cast<const device::RollingSphereModel&>(model.device(0));
  const Vec3 n = Vec3::UnitZ(), Ftot = F + s.net_weight;
  const Vec3 Ft = Ftot - Ftot.dot(n) * n, tt = tau - tau.dot(n) * n;
  const double c_roll = 8 * kPi * kEta * kR * kR * kR + 6 * kPi * kEta * kR * kR * kR;
  const Vec3 w_t = (tt + kR * n.cross(Ft)) / c_roll;
  const Vec3 v = kR * w_t.cross(n);
  EXPECT_LT((o.velocity - v).norm(), 1e-12 * v.norm()) << o.velocity.transpose() << " vs " << v.transpose();
  EXPECT_LT((o.angular_velocity - (w_t + tau.dot(n) / (8 * kPi * kEta * std::pow(kR, 3)) * n)).norm(),
            1e-12 * w_t.norm());
}

TEST(MagnetPlant, CommandsMoveTheSourceAndTheRhsInterpolatesTheSpinAngle) {
  const Vec3 start(0.0, 0.0, 0.15);
  const PlantModel model(magnetPlant(start, Quat::Identity(), true));
  ASSERT_NE(model.commandedMagnet(), nullptr);
  PlantSimulator sim(model);
  ASSERT_TRUE(sim.hasCommandedMagnet());
  // No command yet: the configured pose, zero spin, not stale, however long.
  for (int k = 0; k < 20; ++k) sim.step();
  EXPECT_EQ(sim.magnet().state.position, start);
  EXPECT_EQ(sim.magnet().state.spin_angle, 0.0);
  EXPECT_EQ(sim.magnet().spin_rate, 0.0);
  EXPECT_FALSE(sim.magnet().stale);

  // A command: the pose at once, the spin angle advancing at the commanded rate.
  const Vec3 pos(0.01, 0.02, 0.14);
  const Quat q(Eigen::AngleAxisd(0.5, Vec3::UnitZ()));
  const double theta0 = 0.7, rate = 3.0, t0 = sim.time(), h = model.config().integration.step;
  sim.setMagnetCommand(pos, q, theta0, rate, true);
  // The RHS at a time inside the coming step sees the magnet there (not the sample-and-hold of the step start).
  std::vector<double> y(model.stateSize()), ydot(model.stateSize());
  model.initialState(y.data());
  PlantWorkspace ws = model.makeWorkspace();
  const double t_mid = t0 + 0.37 * h;
  PlantInputs in;
  in.magnet = sim.magnetInput();
  model.derivative(t_mid, y.data(), in, ws, ydot.data());
  const double theta_mid = theta0 + rate * 0.37 * h;
  const Vec3 c(0, 0, kR);
  const Vec3 expect_b = eq3B(magnetMoment(q, theta_mid), c - pos);
  EXPECT_LT((ws.devices[0].field - expect_b).norm(), 1e-12 * expect_b.norm());
  // The angle-held alternative would differ by ~rate * 0.37 ms of rotation: far outside that tolerance.
  EXPECT_GT((eq3B(magnetMoment(q, theta0), c - pos) - expect_b).norm(), 1e-4 * expect_b.norm());

  sim.step();
  EXPECT_EQ(sim.magnet().state.position, pos);
  EXPECT_NEAR(sim.magnet().state.spin_angle, theta0 + rate * h, 1e-12);
  EXPECT_EQ(sim.magnet().spin_rate, rate);
  EXPECT_LT((sim.magnetMoment() - magnetMoment(q, theta0 + rate * h)).norm(), 1e-12);

  // A 1 kHz stream that continues the extrapolation exactly restarts CVODE only where the command jumps: never
  // here (restarts of the sphere's quaternion renormalisation aside).
  auto magnetRestarts = [&] { return sim.stats().reinits - sim.stats().renormalisations; };
  const long reinits = magnetRestarts();
  for (int k = 1; k <= 50; ++k) {
    sim.setMagnetCommand(pos, q, theta0 + rate * (sim.time() - t0), rate, true);
    sim.step();
  }
  EXPECT_LE(magnetRestarts() - reinits, 0);
  EXPECT_NEAR(sim.magnet().state.spin_angle, theta0 + rate * (sim.time() - t0), 1e-9);
  // The same angle wrapped by 2 pi is no jump either.
  const long before_wrap = magnetRestarts();
  sim.setMagnetCommand(pos, q, theta0 + rate * (sim.time() - t0) - 2 * kPi, rate, true);
  sim.step();
  EXPECT_LE(magnetRestarts(), before_wrap);
  // A jump of the angle does restart it.
  const long before_jump = sim.stats().reinits;
  sim.setMagnetCommand(pos, q, theta0 + rate * (sim.time() - t0) + 0.1, rate, true);
  sim.step();
  EXPECT_EQ(sim.stats().reinits, before_jump + 1);

  // The stream stops: extrapolated for 5 ms, then held (stale, rate 0), as the coil commands.
  const double t_last = sim.time();
  const double theta_last = sim.magnet().state.spin_angle;
  sim.setMagnetCommand(pos, q, theta_last, rate, true);
  for (int k = 0; k < 12; ++k) sim.step();
  EXPECT_TRUE(sim.magnet().stale);
  EXPECT_EQ(sim.magnet().spin_rate, 0.0);
  EXPECT_NEAR(sim.magnet().state.spin_angle, theta_last + rate * kMaxCommandExtrapolation, 1e-12);
  EXPECT_GT(sim.time() - t_last, kMaxCommandExtrapolation);

  // Disabled: held where it is (whatever pose the command carries), not spinning.
  const MagnetSnapshot held = sim.magnet();
  sim.setMagnetCommand(Vec3(1, 1, 1), Quat::Identity(), 5.0, 9.0, false);
  for (int k = 0; k < 3; ++k) sim.step();
  EXPECT_EQ(sim.magnet().state.position, held.state.position);
  EXPECT_EQ(sim.magnet().state.spin_angle, held.state.spin_angle);
  EXPECT_EQ(sim.magnet().spin_rate, 0.0);
  EXPECT_FALSE(sim.magnetInput().enabled);
}

// Spins the commanded magnet at `rate` about its x axis for `duration`, commands at every step (1 kHz); the magnet's
// position follows `follow(sphere centre)`. The sphere's rotation angle about `axis` (unwrapped from its dipole) gives
// its mean rate over the last `measure` seconds; when it slips, over the whole slip cycles within them (from the
// first to the last instant the slip omega t - angle has grown by a multiple of 2 pi), so no partial cycle biases it.
struct RunResult {
  double mean_rate = 0.0;     // [rad/s] about `axis`
  int slip_cycles = 0;        // whole slip cycles the mean is taken over (0: synchronous, window mean)
  Vec3 displacement = Vec3::Zero();         // over the whole run
  Vec3 window_displacement = Vec3::Zero();  // over the measuring window
  bool always_on_floor = true;
};
template <class Follow>
RunResult spin(const PlantModel& model, double rate, double duration, double measure, const Vec3& axis,
               Follow&& follow, const Quat& q) {
  PlantSimulator sim(model);
  const Vec3 start = sim.device(0).position;
  const Vec3 m0 = Vec3::UnitZ();
  const Vec3 e1 = m0, e2 = axis.cross(m0);  // angle of m in the plane normal to `axis`, from +z towards axis x z
  auto angle = [&](const DeviceSnapshot& d) {
    const Vec3 m = d.orientation * m0;
    return std::atan2(m.dot(e2), m.dot(e1));
  };
  const double h = model.config().integration.step;
  const int steps = static_cast<int>(std::lround(duration / h));
  const int first = steps - static_cast<int>(std::lround(measure / h));
  double unwrapped = 0.0, prev = angle(sim.device(0));
  std::vector<double> t, a;  // over the measuring window
  RunResult r;
  Vec3 window_start = start;
  for (int k = 0; k < steps; ++k) {
    sim.setMagnetCommand(follow(sim.device(0).position), q, rate * sim.time(), rate, true);
    sim.step();
    const DeviceSnapshot d = sim.device(0);
    const double now = angle(d);
    unwrapped += std::remainder(now - prev, 2 * kPi);
    prev = now;
    if (k + 1 == first) window_start = d.position;
    if (k + 1 >= first) {
      t.push_back(sim.time());
      a.push_back(unwrapped);
    }
    r.always_on_floor = r.always_on_floor && d.outputs.on_floor;
  }
  r.displacement = sim.device(0).position - start;
  r.window_displacement = sim.device(0).position - window_start;
  // Slip s = rate t - angle, relative to the window's start; whole cycles between its first and last 2 pi crossing.
  const double s0 = rate * t.front() - a.front();
  std::size_t i1 = 0, i2 = 0;
  long c_prev = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const long c = static_cast<long>(std::floor((rate * t[i] - a[i] - s0) / (2 * kPi)));
    if (c != c_prev) {
      if (i1 == 0) i1 = i;
      i2 = i;
      r.slip_cycles = static_cast<int>(c - static_cast<long>(std::floor((rate * t[i1] - a[i1] - s0) / (2 * kPi))));
    }
    c_prev = c;
  }
  if (r.slip_cycles >= 2)
    r.mean_rate = (a[i2] - a[i1]) / (t[i2] - t[i1]);
  else
    r.mean_rate = (a.back() - a.front()) / (t.back() - t.front()), r.slip_cycles = 0;
  return r;
}

TEST(MagnetPlant, SlowSpinAboveRollsTheSphereWithoutSlipAtROmega) {
  // Radial position (ch.4 fig.1): the magnet 15 cm above the sphere, spinning about +x, kept above it (as in
  // ch.4 fig.6(a)); the field at the sphere rotates about -x (eq 6: H^-1 x = -x for p = -z), so the sphere
  // rolls with omega = -rate x and v = r omega x n = +r rate y.
  const double d = 0.15, rate = 2.0;
  const PlantModel model(magnetPlant(Vec3(0, 0, kR + d), Quat::Identity(), true));
  const auto& s = dynamic_cast<const device::RollingSphereModel&>(model.device(0));
  const double b_min = kMu0 * kMa / (4 * kPi * d * d * d);
  // Eq 20 (with c = c_roll): the fastest constant actuator rate that keeps it synchronous.
  const double rate_max = s.stepOutRate(b_min) * 0.5;
  std::printf("radial: b_min = %.4g T, eq 20 rate limit %.3g rad/s, commanded %.3g rad/s\n", b_min, rate_max, rate);
  ASSERT_LT(rate, 0.5 * rate_max);
  // Two turns; measured over the second (a whole field period: the steady lag is the same at both ends).
  const double turns = 2.0, T = turns * 2 * kPi / rate, window = T / turns;
  const RunResult r = spin(model, rate, T, window, -Vec3::UnitX(),
                           [&](const Vec3& c) { return Vec3(c.x(), c.y(), kR + d); }, Quat::Identity());
  const double expect = kR * rate * window;
  const double rel = r.window_displacement.y() / expect - 1.0;
  std::printf("radial: rolled %.6g m along +y in the 2nd turn (%.3g s), r omega T = %.6g m (residual %.2g); whole run "
              "%.5g m, x %.2g m, z %.2g m; mean rate about -x %.6g rad/s (residual %.2g)\n",
              r.window_displacement.y(), window, expect, rel, r.displacement.y(), r.displacement.x(),
              r.displacement.z(), r.mean_rate, r.mean_rate / rate - 1.0);
  EXPECT_TRUE(r.always_on_floor);
  EXPECT_NEAR(rel, 0.0, 1e-3);
  EXPECT_NEAR(r.mean_rate / rate, 1.0, 1e-3);
  EXPECT_LT(std::abs(r.displacement.x()), 1e-3 * expect);
  EXPECT_LT(std::abs(r.displacement.z()), 1e-9);
}

TEST(MagnetPlant, AboveStepOutTheSphereSlipsAsThe1DofModelPredicts) {
  // Axial position (ch.4 fig.1): the sphere on the magnet's spin axis (world +y), 15 cm away, the magnet kept there
  // as the sphere rolls along x (rotation about y rolls it at r omega x^); there the field has
  // the constant magnitude mu0 m_a / (4 pi d^3) (eq 14 with m_a . p = 0) and rotates about +y at the magnet's rate,
  // so the seed's 1-DOF model applies: synchronous below omega_so = m |B| / c, and above it the mean rate
  // omega - sqrt(omega^2 - omega_so^2) (phi' = omega - omega_so sin(phi) of the lag). Rolling: c = c_r + c_t r^2.
  const double d = 0.15;
  const Quat q = Quat::FromTwoVectors(Vec3::UnitX(), Vec3::UnitY());  // spin axis along world +y
  // The field at the sphere starts along -z (H m_a = -m_a): start the dipole there too (roll pi about x).
  const PlantModel model(magnetPlant(Vec3(0, -d, kR), q, true, kPi));
  const auto& s = dynamic_cast<const device::RollingSphereModel&>(model.device(0));
  const double B = kMu0 * kMa / (4 * kPi * d * d * d);
  const double w_so = s.stepOutRate(B), w_free = s.freeStepOutRate(B);
  std::printf("axial: |B| = %.4g T, step-out m|B|/(c_r + c_t r^2) = %.4g rad/s (m|B|/(8 pi eta r^3) = %.4g)\n", B,
              w_so, w_free);
  for (const double ratio : {0.5, 0.97, 1.05, 1.5, 2.0, 3.0}) {
    const double w = ratio * w_so;
    const double expect = ratio <= 1.0 ? w : w - std::sqrt(w * w - w_so * w_so);
    const double T = ratio < 1.2 ? 10.0 : 4.0, measure = T - 1.0;  // slip cycles are long just above step-out
    const RunResult r = spin(model, w, T, measure, Vec3::UnitY(),
                             [&](const Vec3& c) { return Vec3(c.x(), c.y() - d, kR); }, q);
    std::printf("axial: omega = %.2f omega_so = %.4g rad/s: mean sphere rate %.4g rad/s over %d slip cycles, 1-DOF "
                "%.4g (residual %.2g); rolled %.3g mm\n", ratio, w, r.mean_rate, r.slip_cycles, expect,
                r.mean_rate / expect - 1.0, r.displacement.norm() * 1e3);
    EXPECT_TRUE(r.always_on_floor);
    EXPECT_NEAR(r.mean_rate / expect, 1.0, ratio <= 1.0 ? 0.001 : 0.01) << "ratio " << ratio;
    EXPECT_EQ(r.slip_cycles == 0, ratio <= 1.0) << "ratio " << ratio;
  }
  // Between the rolling and the free-rotation step-out (1.5 omega_so < 1.75 omega_so) the sphere is already
  // asynchronous: the floor contact adds c_t r^2 to the rotational drag.
  EXPECT_LT(1.5 * w_so, w_free);
}

TEST(MagnetPlant, ConfigKeysCommandedFloorAndMagnetStateRate) {
  const std::string dir = ::testing::TempDir();
  const std::string sphere = configPath("devices/rolling_sphere.yaml");
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + name;
    std::ofstream(p) << text;
    return p;
  };
  const std::string base = "floor: {height: 0.01}\npublish: {magnet_state_rate: 250}\ndevices:\n  - file: " + sphere +
                           "\n    initial_position: [0, 0, 0.01635]\n";
  const std::string ok = write("mp_ok.yaml", base + "field_sources:\n  - type: rotating_dipole\n    moment: 12.6\n"
                                                    "    position: [0, 0, 0.2]\n    commanded: true\n");
  const PlantConfig c = loadPlantConfig(ok);
  EXPECT_TRUE(c.floor.present);
  EXPECT_EQ(c.floor.height, 0.01);
  EXPECT_EQ(c.publish.magnet_state_rate, 250.0);
  ASSERT_EQ(c.field_sources.size(), 1u);
  EXPECT_TRUE(c.field_sources[0].commanded);
  const PlantModel model(c);
  EXPECT_NE(model.commandedMagnet(), nullptr);
  EXPECT_EQ(model.device(0).type(), DeviceType::kRollingSphere);

  auto error = [](const std::string& p) {
    try {
      loadPlantConfig(p);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string two = write("mp_two.yaml", base + "field_sources:\n"
                                                      "  - {type: rotating_dipole, moment: 1, position: [0, 0, 1], commanded: true}\n"
                                                      "  - {type: rotating_dipole, moment: 1, position: [0, 1, 1], commanded: true}\n");
  EXPECT_NE(error(two).find("at most one rotating_dipole may be commanded"), std::string::npos) << error(two);
  const std::string sunk = write("mp_sunk.yaml", "floor: {height: 0.02}\ndevices:\n  - file: " + sphere +
                                                     "\n    initial_position: [0, 0, 0.01]\n");
  EXPECT_NE(error(sunk).find("starts inside the floor"), std::string::npos) << error(sunk);
  // The shipped permanent-magnet plant.
  const PlantModel shipped(loadPlantConfig(configPath("plant_magnet.yaml")));
  EXPECT_NE(shipped.commandedMagnet(), nullptr);
  EXPECT_TRUE(shipped.floor().present);
  // Without a commanded magnet nothing changes: the default plant has no magnet source.
  EXPECT_EQ(PlantModel(testing::seedPlant()).commandedMagnet(), nullptr);
}

}  // namespace
}  // namespace rotamag::plant

namespace rotamag::plant {
namespace {

// A streamed magnet command (idl/magnet.idl MagnetCommand.schedule): played between samples; past its end the
// magnet keeps spinning at the last rate (ch.4 eq 22: a spinning magnet pulls far less than a stopped one), holds
// its orientation and moves to the safe position at the safe speed per axis, flagged stale.
TEST(MagnetPlant, StreamedScheduleIsPlayedThenTheMagnetSpinsOnWhileRetracting) {
  const Vec3 start(0.0, 0.0, 0.15);
  const PlantModel model(magnetPlant(start, Quat::Identity(), true));
  PlantSimulator sim(model);
  const double period = 0.004, rate = 40.0, speed = 0.05;
  const Vec3 p0(0.01, 0.0, 0.12), v(0.02, 0.0, 0.0), safe(0.0, 0.0, 0.28);
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  drive::OutputSchedule s;
  s.period = period;
  s.count = 31;  // 120 ms
  for (int j = 0; j < s.count; ++j) {
    drive::OutputFrame& f = s.samples[j];
    f.count = 8;
    const double t = j * period;
    for (int i = 0; i < 3; ++i) {
      f.value[i] = p0[i] + v[i] * t;
      f.rate[i] = v[i];
    }
    const double qv[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int i = 0; i < 4; ++i) f.value[3 + i] = qv[i];
    f.value[7] = 0.5 + rate * t;
    f.rate[7] = rate;
  }
  const double t0 = sim.time();
  sim.setMagnetSchedule(s, safe, speed, true);
  while (sim.time() - t0 < 0.1) {
    sim.step();
    const double t = sim.time() - t0;
    const MagnetSnapshot m = sim.magnet();
    EXPECT_LT((m.state.position - (p0 + v * t)).norm(), 1e-12);
    EXPECT_NEAR(m.state.spin_angle, 0.5 + rate * t, 1e-9);
    EXPECT_FALSE(m.stale);
  }
  // 0.5 s past the end (t = 0.12 s): still spinning at 40 rad/s, heading to the safe point at 0.05 m/s per axis.
  const Vec3 p_end = p0 + v * 0.12;
  while (sim.time() - t0 < 0.62 - 1e-9) sim.step();
  const MagnetSnapshot m = sim.magnet();
  EXPECT_TRUE(m.stale);
  EXPECT_NEAR(m.spin_rate, rate, 1e-12);
  EXPECT_NEAR(m.state.spin_angle, 0.5 + rate * (sim.time() - t0), 1e-9);
  EXPECT_NEAR(m.state.position.x(), 0.0, 1e-12) << "x reached its safe value (0.0124 m at 0.05 m/s)";
  EXPECT_NEAR(m.state.position.z(), p_end.z() + speed * (sim.time() - t0 - 0.12), 1e-9);
  EXPECT_LT(m.state.orientation.angularDistance(q), 1e-12);
}

}  // namespace
}  // namespace rotamag::plant
