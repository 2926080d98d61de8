// The permanent-magnet rig end to end (seed ch.4): plant simulator with the actuator magnet and the rolling sphere,
// the actuator-motor drive and the field planner as real processes on the simulated clock. The planner re-solves
// the magnet's spin axis from eq 5 at every step, from the device's position and the magnet's measured one; the
// test checks what the plant does: the field axis the magnet makes at the device (eq 6 of the magnet's actual
// spin axis, from rotamag/magnet/state) and how the sphere rolls.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/rk4.h"
#include "rotamag/magnet/spin_law.h"
#include "rotamag/magnet/spin_law_force.h"
#include "support/magnet_stack.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

constexpr double kRadius = 6.35e-3;  // deploy/config/devices/rolling_sphere.yaml

struct Stats {
  double max_axis_error_deg = 0, mean_axis_error_deg = 0;
  Vec3 mean_velocity = Vec3::Zero();
};

Stats stats(const std::vector<MagnetRigSample>& r, const Vec3& w_h) {
  Stats s;
  if (r.size() < 2) return s;
  for (const auto& x : r) {
    const double e = fieldAxisErrorDeg(x, w_h);
    s.max_axis_error_deg = std::max(s.max_axis_error_deg, e);
    s.mean_axis_error_deg += e / r.size();
  }
  s.mean_velocity = (r.back().device - r.front().device) / (r.back().t - r.front().t);
  return s;
}

msg::MagnetTask rollTask(const Vec3& direction, double spin_rate) {
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_RELATIVE);
  t.direction(rotamag::dds::toMsg(direction));
  t.offset(rotamag::dds::toMsg(Vec3(0, 0, -0.15)));  // p: the device 15 cm below the magnet (the radial position)
  t.spin_rate(spin_rate);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  return t;
}

// The planner's-loss cases: the magnet rolls the sphere +x at 1 rad/s for 5 s, then the planner is SIGKILLed.
// False if the drive was not running a spin when the kill came.
bool rollThenKillThePlanner(MagnetStack& stack) {
  stack.waitReady();
  stack.sendTask(rollTask(Vec3::UnitX(), 1.0));
  stack.advance(5.0);
  const auto d = stack.latestDrive();
  if (!(d && !d->retracting() && d->spin_rate() > 0.5)) return false;
  stack.planner()->kill9();
  return true;
}

// Advances up to 20 s of model time until the drive reports the magnet at the retract point.
bool waitAtRetract(MagnetStack& stack) {
  for (int i = 0; i < 200; ++i) {
    stack.advance(0.1);
    const auto d = stack.latestDrive();
    if (d && d->at_retract()) return true;
  }
  return false;
}

}  // namespace

// Fig.6(a)/7(a) with the sphere: the magnet held 15 cm above, the field turning about z x v. A sphere rolling
// without slip while synchronous moves at r times the field's mean rate, which in the radial position is the
// magnet's (1.2 rad/s here, below eq 20's 1.96 rad/s there).
TEST(MagnetRig, RelativePlacementRollsTheSphereWithTheFieldAxisHeld) {
  MagnetStack stack({"magnet_rig_relative"});
  stack.waitReady();
  const double rate = 1.2;
  stack.sendTask(rollTask(Vec3::UnitX(), rate));
  stack.advance(6.0);  // the magnet comes down from the retract point (<= 50 mm/s) and turns its axis
  auto st = stack.latestPlanner();
  ASSERT_TRUE(st && st->active()) << stack.logs();
  const auto rec = stack.record(8.0);
  ASSERT_GT(rec.size(), 500u) << stack.logs();
  const Stats s = stats(rec, Vec3::UnitY());
  std::printf("relative: v = [%.3f %.3f %.3f] mm/s (r w = %.3f), field axis error mean %.3f max %.3f deg\n",
              s.mean_velocity.x() * 1e3, s.mean_velocity.y() * 1e3, s.mean_velocity.z() * 1e3, kRadius * rate * 1e3,
              s.mean_axis_error_deg, s.max_axis_error_deg);
  EXPECT_NEAR(s.mean_velocity.x(), kRadius * rate, 0.1 * kRadius * rate);
  EXPECT_LT(std::abs(s.mean_velocity.y()), 0.05 * kRadius * rate);
  EXPECT_LT(s.max_axis_error_deg, 0.5);
  // The magnet followed the device (relative placement): 15 cm above it.
  EXPECT_LT((rec.back().magnet - (rec.back().device + Vec3(0, 0, 0.15))).norm(), 2e-3);
}

// Fig.7(b): the magnet follows a rectangular detour independent of the sphere (along x, up 40 mm, along x, back
// down); eq 5 keeps the field at the device turning about w_h = y; the sphere keeps rolling at its straight-run
// speed (within 30 %).
TEST(MagnetRig, TrajectoryDetourKeepsTheFieldAxisAndTheSpeed) {
  MagnetStack stack({"magnet_rig_detour"});
  stack.waitReady();
  const auto start = stack.latest();
  ASSERT_TRUE(start);
  const double rate = 0.6, slow = 3.16e-3, fast = 9.47e-3;
  const Vec3 a = start->device + Vec3(-0.01, 0, 0.15);
  std::vector<Vec3> corners{a, a + Vec3(0.04, 0, 0), a + Vec3(0.04, 0, 0.04), a + Vec3(0.08, 0, 0.04),
                            a + Vec3(0.08, 0, 0), a + Vec3(0.14, 0, 0)};
  std::vector<double> speeds{0, slow, fast, slow, fast, slow};
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_TRAJECTORY);
  t.field_axis(rotamag::dds::toMsg(Vec3::UnitY()));  // the seed's fixed w_h (fig.7: [-1, 0, 0] in its frame)
  t.direction(rotamag::dds::toMsg(Vec3::UnitX()));
  for (std::size_t i = 0; i < corners.size(); ++i) {
    msg::MagnetWaypoint w;
    w.position(rotamag::dds::toMsg(corners[i]));
    w.speed(speeds[i]);
    t.trajectory().push_back(w);
  }
  t.spin_rate(rate);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  stack.sendTask(t);
  stack.advance(4.0);  // down from the retract point to the trajectory
  const auto straight = stack.record(6.0);             // first leg (the trajectory's t = 4..10 s)
  stack.advance(2.7);                                  // leg ends at t = 12.7 s
  const auto detour = stack.record(4.2 + 12.7 + 4.2);  // up, across, down (t = 12.7 .. 33.8 s)
  const Stats s0 = stats(straight, Vec3::UnitY()), s1 = stats(detour, Vec3::UnitY());
  const double z_span = [&] {
    double lo = 1e9, hi = -1e9;
    for (const auto& x : detour) lo = std::min(lo, x.magnet.z()), hi = std::max(hi, x.magnet.z());
    return hi - lo;
  }();
  std::printf("detour: straight %.3f mm/s, detour %.3f mm/s (r w = %.3f); field axis error max %.3f / %.3f deg; "
              "magnet rose %.1f mm\n",
              s0.mean_velocity.x() * 1e3, s1.mean_velocity.x() * 1e3, kRadius * rate * 1e3, s0.max_axis_error_deg,
              s1.max_axis_error_deg, z_span * 1e3);
  EXPECT_GT(z_span, 0.035) << "the magnet did not follow the detour\n" << stack.logs();
  EXPECT_GT(s0.mean_velocity.x(), 0.5 * kRadius * rate);
  EXPECT_NEAR(s1.mean_velocity.x(), s0.mean_velocity.x(), 0.3 * s0.mean_velocity.x());
  EXPECT_LT(s0.max_axis_error_deg, 0.5);
  EXPECT_LT(s1.max_axis_error_deg, 0.5);
}

// Killing the planner: the motor drive's watchdog (0.08 s, motor_drive.yaml) starts its safe action — retract
// (rise to the retract point spinning far above step-out, brake there: docs/drive.md "Safe state") — and the
// magnet ends there, still.
TEST(MagnetRig, PlannerKilledDriveRetracts) {
  MagnetStack stack({"magnet_rig_planner_killed"});
  ASSERT_TRUE(rollThenKillThePlanner(stack)) << stack.logs();
  const double killed = stack.now();
  double retracting_after = -1;
  for (int i = 0; i < 300 && retracting_after < 0; ++i) {
    stack.advance(0.01);
    const auto d = stack.latestDrive();
    if (d && d->retracting()) retracting_after = stack.now() - killed;
  }
  std::printf("planner killed: retracting after %.3f s of model time\n", retracting_after);
  ASSERT_GT(retracting_after, 0) << stack.logs();
  EXPECT_LT(retracting_after, 0.08 + 0.2);  // the watchdog plus the status period and a setpoint's age
  EXPECT_TRUE(waitAtRetract(stack)) << stack.logs();
  const auto last = stack.latest();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->spin_rate, 0.0);
  EXPECT_GT(last->magnet.z() - last->device.z(), 0.25);
}

namespace {

// The sphere's ch.5 coefficient K = mu0 |m| |M| / (8 pi d^3 c) (eq 3), c its rolling drag c_roll = 14 pi eta r^3
// (devices/rolling_sphere.yaml, plant_magnet.yaml: eta 2.5 Pa s, unit wall factors).
constexpr double kMd = 0.296, kMa = 12.6, kEta = 2.5;
double sphereK(double d) {
  const double c = 14 * kPi * kEta * kRadius * kRadius * kRadius;
  return kMu0 * kMd * kMa / (8 * kPi * d * d * d * c);
}

struct ForceAverages {
  double lateral = 0, attraction = 0, speed = 0;
};

// Time averages over the record: F along Omega x p^ and toward the magnet (ch.5 fig.2), and the rolling speed.
ForceAverages forceAverages(const std::vector<MagnetRigSample>& r, const Vec3& along) {
  ForceAverages a;
  for (const auto& x : r) {
    const Vec3 p = (x.device - x.magnet).normalized();
    const Vec3 omega = x.spin_rate >= 0 ? x.spin_axis : Vec3(-x.spin_axis);
    a.lateral += x.force.dot(omega.cross(p)) / r.size();
    a.attraction += -x.force.dot(p) / r.size();
  }
  a.speed = (r.back().device - r.front().device).dot(along) / (r.back().t - r.front().t);
  return a;
}

}  // namespace

// Independent integration of ch.5 eqs 1-3 for this device: the law drives theta, the sphere's angle phi about the
// rolling axis follows c_roll dphi/dt = ((m x B) + (r n) x F) . a (RK4). The second term is the rolling contact's:
// a rolling sphere turns under the force as well as the couple (docs/physics.md "Rolling sphere"), which the
// 1-DOF law of ch.5 leaves out (about -9 % of the lateral force at K_hat/K = 0.5 for this sphere at 150 mm).
// Frame of ch.5 fig.2: device at p = d z, actuator spinning about +x, M(theta) = |M| [0, -sin, cos]; the floor is
// on the device's far side (free-space normal n = -z), the device turns about a = -x. Averages over the last
// `average` law periods: lateral = -F_y (along Omega x p^), attraction = -F_z.
magnet::SpinLawMeanForce coupledLawAverages(double d, double ratio, bool with_contact, int periods = 12,
                                            int average = 2) {
  const double c = 14 * kPi * kEta * kRadius * kRadius * kRadius;
  const double k_hat = ratio * sphereK(d);
  const double period = magnet::spinLawPeriod(k_hat);
  const int steps = 4000;
  const double dt = period / steps;
  const Vec3 p(0, 0, d), n(0, 0, -1), a(-1, 0, 0);
  auto force = [&](double theta, double phi, Vec3* torque) {
    const Vec3 m_a = kMa * Vec3(0, -std::sin(theta), std::cos(theta));
    const Vec3 m_d = kMd * Vec3(0, std::sin(phi), std::cos(phi));
    if (torque) *torque = m_d.cross(magnet::dipoleFieldB(m_a, p));
    return magnet::dipoleForce(m_a, m_d, p);
  };
  using State = Eigen::Vector2d;  // theta, phi
  auto f = [&](double, const State& x) {
    Vec3 tau;
    const Vec3 F = force(x[0], x[1], &tau);
    const double drive = (tau + (with_contact ? Vec3(kRadius * n.cross(F)) : Vec3::Zero())).dot(a);
    return State(magnet::spinLawRate(k_hat, x[0]), drive / c);
  };
  State x(0.0, 0.0);
  Vec3 sum = Vec3::Zero();
  int count = 0;
  for (int k = 0; k < periods * steps; ++k) {
    if (k >= (periods - average) * steps) {
      sum += force(x[0], x[1], nullptr);
      ++count;
    }
    x = magnet::rk4Step(f, k * dt, x, dt);
  }
  const Vec3 mean = sum / count;
  return {-mean.y(), -mean.z()};
}

// Seed ch.5: the law theta' = K_hat (1 + 3 cos^2 theta)^(3/2) keeps the device's lag at asin(K_hat / K), which turns
// the attraction into a lateral push. The plant integrates the sphere's own rolling dynamics (6-DOF with the
// contact, CVODE) under the motor drive's law; its cycle-averaged force must match the integration above within
// 5 % (the ideal 1-DOF quadrature of magnet::spinLawCycleAveragedForce is printed beside it). One stack, the sphere
// rolled back and forth (-x, +x, -x) so that it stays under the magnet's reach.
TEST(MagnetRig, LateralLawForceMatchesTheSpinLaw) {
  const double d = 0.15;
  const double k = sphereK(d);
  for (double ratio : {0.5, 0.9, 1.0}) {
    MagnetStack stack({"magnet_rig_lateral_" + std::to_string(static_cast<int>(ratio * 100))});
    stack.waitReady();
    // The magnet comes down over the sphere at a slow constant spin (1.9 mm/s of rolling), then the law takes over.
    stack.sendTask(rollTask(Vec3::UnitX(), 0.3));
    stack.advance(4.0);
    const double k_hat = ratio * k;
    const double period = magnet::spinLawPeriod(k_hat);
    msg::MagnetTask t = rollTask(Vec3::UnitX(), magnet::spinLawMeanFrequency(k_hat) * 2 * kPi);
    t.profile(msg::SPIN_PROFILE_LATERAL_LAW);
    stack.sendTask(t);
    stack.advance(period);
    const auto law = forceAverages(stack.record(period), Vec3::UnitX());
    const auto coupled = coupledLawAverages(d, ratio, true);
    const auto ideal = magnet::spinLawCycleAveragedForce(kMd, kMa, d, std::min(ratio, 1.0));
    std::printf("K_hat/K %.2f (K %.3f rad/s): plant lateral %.4g N, attraction %.4g N, speed %.2f mm/s (synchronous "
                "%.2f); integration %.4g / %.4g N; ideal 1-DOF %.4g / %.4g N\n",
                ratio, k, law.lateral, law.attraction, law.speed * 1e3,
                kRadius * magnet::spinLawMeanFrequency(k_hat) * 2 * kPi * 1e3, coupled.lateral, coupled.attractive,
                ideal.lateral, ideal.attractive);
    const double scale = std::hypot(coupled.lateral, coupled.attractive);
    EXPECT_NEAR(law.lateral, coupled.lateral, 0.05 * scale) << ratio;
    EXPECT_NEAR(law.attraction, coupled.attractive, 0.05 * scale) << ratio;
  }
}

// Ch.5 with the gain searched online (planner lateral_search): the law's mean rate rises while the sphere keeps up
// and backs off when its rolling speed shows a step-out. The sphere goes round a circle (radius 60 mm) so that it
// stays under the magnet's reach for the whole search. Afterwards: mostly synchronous well above eq 20's constant
// spin limit, as fast as a constant spin of the same mean rate, and pulled less than by it and at most half as hard
// as by a slow synchronous constant spin.
// The safe state's spin (ch.4 eq 22): the planner killed while the magnet rolls the sphere, the drive's watchdog
// retracts the magnet spinning at retract.spin_rate (125 rad/s in motor_drive.yaml, far above the sphere's
// step-out) and brakes only at the retract point. Spinning that fast, the sphere's moment stands nearly still and
// the magnetic force averaged over whole revolutions nearly vanishes, where a stopped magnet at the same distance
// pulls with up to the aligned dipoles' 3 mu0 m_a m_d / (2 pi d^4) (independent of the plant's field model).
TEST(MagnetRig, RetractSpinsFarAboveStepOutAndTheMeanForceVanishes) {
  constexpr double kRetractSpin = 125.0;  // deploy/config/motor_drive.yaml retract.spin_rate
  MagnetStack stack({"magnet_rig_retract_spin"});
  ASSERT_TRUE(rollThenKillThePlanner(stack)) << stack.logs();
  const auto rec = stack.record(2.0);  // the watchdog (0.08 s), the spin-up (~0.25 s) and the first of the rise
  ASSERT_GT(rec.size(), 200u) << stack.logs();
  // The window: from the sample where the spin is up to whole revolutions later (as many as the record holds).
  std::size_t first = 0;
  while (first < rec.size() && std::abs(rec[first].spin_rate) < 0.99 * kRetractSpin) ++first;
  ASSERT_LT(first, rec.size()) << "the magnet never spun up to retract.spin_rate\n" << stack.logs();
  const double revolutions = std::floor((rec.back().t - rec[first].t) * kRetractSpin / (2 * kPi));
  ASSERT_GE(revolutions, 10.0) << "too short a record at full spin";
  const double t_end = rec[first].t + revolutions * 2 * kPi / kRetractSpin;
  Vec3 mean_force = Vec3::Zero();
  double mean_aligned = 0, min_spin = kRetractSpin, rise = 0;
  int n = 0;
  for (std::size_t i = first; i < rec.size() && rec[i].t <= t_end; ++i, ++n) {
    const double dist = (rec[i].magnet - rec[i].device).norm();
    mean_force += rec[i].force;
    mean_aligned += 3 * kMu0 * kMa * kMd / (2 * kPi * std::pow(dist, 4));
    min_spin = std::min(min_spin, std::abs(rec[i].spin_rate));
    rise = rec[i].magnet.z() - rec[first].magnet.z();
  }
  mean_force /= n;
  mean_aligned /= n;
  const double travel = (rec.back().device - rec.front().device).norm();
  std::printf("retract spin: %.0f revolutions at >= %.1f rad/s while the magnet rose %.1f mm: mean force |f| = %.3g N "
              "(x %.3g, y %.3g, z %.3g), a stopped aligned magnet at the same distances %.3g N (ratio %.3f); the "
              "sphere moved %.2f mm in the 2 s\n",
              revolutions, min_spin, rise * 1e3, mean_force.norm(), mean_force.x(), mean_force.y(), mean_force.z(),
              mean_aligned, mean_force.norm() / mean_aligned, travel * 1e3);
  EXPECT_GT(min_spin, 0.95 * kRetractSpin) << "the spin was not held on the way";
  EXPECT_GT(rise, 5e-3) << "the magnet did not rise while spinning";
  EXPECT_LT(mean_force.norm(), 0.1 * mean_aligned) << "the mean force did not vanish (ch.4 eq 22)";
  EXPECT_LT(travel, 2 * kRadius) << "the sphere was dragged along";
  // Then the retract point, and the spin stops there.
  EXPECT_TRUE(waitAtRetract(stack)) << stack.logs();
  const auto last = stack.latest();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->spin_rate, 0.0);
}

TEST(MagnetRig, LateralSearchStaysSynchronousAndPullsLess) {
  const double k = sphereK(0.15);
  // A search that starts near K and moves on quickly (the shipped one starts at 0.5 rad/s, 3 %/s).
  const std::string scratch = scratchDir("magnet_rig_search_config");
  const std::string config_dir = sourceDir() + "/deploy/config/";
  YAML::Node cfg = YAML::LoadFile(config_dir + "planner_magnet.yaml");
  cfg["plant"] = config_dir + "plant_magnet.yaml";
  cfg["device"] = config_dir + "devices/rolling_sphere.yaml";
  cfg["lateral_search"]["initial_rate"] = 0.8 * 2.59 * k;  // the law's mean rate at K_hat = 0.8 K (2 pi / I = 2.59)
  cfg["lateral_search"]["raise_rate"] = 0.05;
  cfg["lateral_search"]["window"] = 1.0;
  cfg["lateral_search"]["settle"] = 2.0;
  const std::string planner_yaml = scratch + "/planner_magnet.yaml";
  {
    std::ofstream out(planner_yaml);
    out << cfg;
  }
  MagnetStack stack({"magnet_rig_search", "plant_magnet.yaml", planner_yaml});
  stack.waitReady();
  std::vector<Vec3> circle;
  const double radius = 0.06;
  for (int lap = 0; lap < 12; ++lap)
    for (int i = 0; i < 72; ++i) {
      const double a = 2 * kPi * i / 72 - kPi / 2;
      circle.push_back(Vec3(radius * std::cos(a), radius + radius * std::sin(a), kRadius));
    }
  auto task = [&](msg::SpinProfile profile, double rate, bool step_out) {
    msg::MagnetTask t;
    t.placement(msg::PLACEMENT_RELATIVE);
    t.offset(rotamag::dds::toMsg(Vec3(0, 0, -0.15)));
    for (const Vec3& p : circle) t.path().push_back(rotamag::dds::toMsg(p));
    t.spin_rate(rate);
    t.profile(profile);
    t.allow_step_out(step_out);
    t.enable(true);
    return t;
  };
  stack.sendTask(task(msg::SPIN_PROFILE_CONSTANT, 0.3, false));  // the magnet comes down over the sphere
  stack.advance(4.0);
  stack.sendTask(task(msg::SPIN_PROFILE_LATERAL_SEARCH, 3.0 * k, false));
  stack.advance(20.0);
  // Judge the search over 10 s: the device's speed over 1 s windows against a synchronous roll at the mean rate.
  double rate_sum = 0;
  int synchronous = 0, windows = 0;
  double attraction = 0, samples = 0, speed = 0;
  for (int w = 0; w < 10; ++w) {
    const auto st = stack.latestPlanner();
    ASSERT_TRUE(st && st->active()) << stack.logs();
    const double rate = st->spin_rate();
    const auto r = stack.record(1.0);
    double path = 0;
    for (std::size_t i = 1; i < r.size(); ++i) path += (r[i].device - r[i - 1].device).norm();
    const double v = path / (r.back().t - r.front().t);
    speed += v / 10;
    rate_sum += rate / 10;
    ++windows;
    if (v > 0.8 * kRadius * rate) ++synchronous;
    for (const auto& x : r) attraction += -x.force.dot((x.device - x.magnet).normalized()), ++samples;
  }
  attraction /= samples;
  const int step_outs = stack.latestPlanner()->step_outs();
  // A constant spin at the same mean rate (allowed to step out), then a synchronous one at 0.6 K.
  auto constantRun = [&](double rate) {
    stack.sendTask(task(msg::SPIN_PROFILE_CONSTANT, rate, true));
    stack.advance(3.0);
    const auto r = stack.record(5.0);
    double path = 0, att = 0;
    for (std::size_t i = 1; i < r.size(); ++i) path += (r[i].device - r[i - 1].device).norm();
    for (const auto& x : r) att += -x.force.dot((x.device - x.magnet).normalized()) / r.size();
    return std::make_pair(path / (r.back().t - r.front().t), att);
  };
  const auto same_rate = constantRun(rate_sum);
  const auto slow = constantRun(0.6 * k);
  std::printf("search: mean rate %.3f rad/s (K %.3f, K_hat/K %.2f), %d of %d windows synchronous, %d step-outs, "
              "speed %.2f mm/s, attraction %.4g N; constant at the same rate: %.2f mm/s, %.4g N; constant at 0.6 K: "
              "%.2f mm/s, %.4g N\n",
              rate_sum, k, rate_sum / (2.59 * k), synchronous, windows, step_outs, speed * 1e3, attraction,
              same_rate.first * 1e3, same_rate.second, slow.first * 1e3, slow.second);
  EXPECT_GE(synchronous, 7);
  EXPECT_GT(rate_sum, 1.2 * k);  // the search went well above eq 20's constant-spin limit
  // A sphere rolling without slip moves at r times its rotation rate, so the law's push cannot make it faster than
  // a constant spin that stays synchronous; here the constant spin at the same mean rate (2.5 K) does stay
  // synchronous (eq 20 is only sufficient: the lag catches up where the field turns slowly, and the contact couple
  // helps), so the law rolls as fast, not faster (docs/physics.md "The ch.5 law on a rolling sphere"). What the
  // law buys is the force: less attraction than either constant spin.
  EXPECT_GT(speed, 0.85 * same_rate.first);
  EXPECT_LT(attraction, 0.75 * same_rate.second);
  EXPECT_LT(attraction, 0.5 * slow.second);
}

// Seed ch.4 fig.6: the threaded capsule in the 22.2 mm lumen along y (plant_magnet_lumen.yaml), the magnet held at
// |p| = 125 mm and spun at 5 rad/s. (a) radial, p = [0, 0, -125] mm: the seed measured 3.4 mm/s; (b), (c)
// p = [0, -+72.2, -102] mm with the spin axis from eq 5 (non-intuitive: perpendicular to w_h): the force hinders
// in (b) (seed 1.5 mm/s) and helps in (c) (seed 4.3 mm/s). The field axis at the capsule within 0.5 deg throughout.
TEST(MagnetRig, CapsuleInTheLumenAtTheSeedPositions) {
  struct Row {
    const char* name;
    Vec3 p;
    double speed = 0, max_axis_error = 0;
  };
  std::vector<Row> rows{{"fig6a", Vec3(0, 0, -0.125)}, {"fig6b", Vec3(0, -0.0722, -0.102)},
                        {"fig6c", Vec3(0, 0.0722, -0.102)}};
  for (Row& row : rows) {
    MagnetStack stack({std::string("magnet_rig_capsule_") + row.name, "plant_magnet_lumen.yaml",
                       "planner_magnet_capsule.yaml", "capsule1"});
    stack.waitReady();
    msg::MagnetTask t;
    t.placement(msg::PLACEMENT_RELATIVE);
    t.offset(rotamag::dds::toMsg(row.p));
    t.direction(rotamag::dds::toMsg(Vec3(0, -1, 0)));
    t.spin_rate(5.0);
    t.profile(msg::SPIN_PROFILE_CONSTANT);
    t.enable(true);
    stack.sendTask(t);
    stack.advance(6.0);  // down from the retract point, axis turned
    const auto st = stack.latestPlanner();
    ASSERT_TRUE(st && st->active()) << stack.logs();
    const Vec3 w_h(st->field_axis().x(), st->field_axis().y(), st->field_axis().z());
    const auto rec = stack.record(6.0);
    ASSERT_GT(rec.size(), 500u);
    const Stats s = stats(rec, w_h);
    row.speed = -s.mean_velocity.y();
    row.max_axis_error = s.max_axis_error_deg;
    std::printf("%s: p = [%.1f %.1f %.1f] mm, capsule %.2f mm/s along -y, spin %.2f rad/s (limited %d), field axis "
                "error max %.3f deg\n",
                row.name, row.p.x() * 1e3, row.p.y() * 1e3, row.p.z() * 1e3, row.speed * 1e3, st->spin_rate(),
                st->spin_limited(), row.max_axis_error);
    EXPECT_LT(row.max_axis_error, 0.5) << row.name;
    EXPECT_NEAR(st->spin_rate(), 5.0, 1e-9) << row.name << ": within ch.4 eq 20 at 125 mm";
  }
  EXPECT_GE(rows[0].speed, 2e-3);               // the bound (seed 3.4 mm/s; no slip 5.6)
  EXPECT_LT(rows[0].speed, 5.6e-3);
  EXPECT_LT(rows[1].speed, rows[0].speed);      // fig.6(b): the force hinders
  EXPECT_GT(rows[2].speed, rows[0].speed);      // fig.6(c): it helps
}

// Seed ch.4 fig.8: the sphere through a curved lumen (plant_magnet_curved_lumen.yaml: a quarter circle of 200 mm
// radius) with the actuator's spin axis fixed at [-0.71, 0, 0.71] and |p| = 150 mm; the planner moves the magnet
// among the eq 13 solutions so that the field axis stays perpendicular to the lumen. End to end, within 2 deg.
TEST(MagnetRig, CurvedLumenWithAFixedActuatorAxis) {
  MagnetStack stack({"magnet_rig_curved", "plant_magnet_curved_lumen.yaml", "planner_magnet.yaml", "sphere1"});
  stack.waitReady();
  const Vec3 centre(-0.2, 0, 0);
  const double radius = 0.2, z = -4.75e-3;  // the sphere's centre on the bottom of the bore
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_FIXED_AXIS);
  t.actuator_axis(rotamag::dds::toMsg(Vec3(-0.70710678, 0, 0.70710678)));
  t.distance(0.15);
  for (int i = 0; i <= 90; ++i) {
    const double a = kPi / 2 * i / 90;
    t.path().push_back(rotamag::dds::toMsg(Vec3(centre.x() + radius * std::cos(a), radius * std::sin(a), z)));
  }
  t.spin_rate(1.0);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  stack.sendTask(t);
  stack.advance(5.0);
  double worst = 0, sum = 0;
  int n = 0;
  bool done = false;
  const Vec3 end(centre.x(), radius, z);
  for (int s = 0; s < 200 && !done; ++s) {
    const auto r = stack.record(1.0);
    for (const auto& x : r) {
      // While the planner drives it: the last 5 mm end the task (path_end_tolerance) and the magnet retracts.
      if ((x.device - end).norm() < 0.005) continue;
      Vec3 radial = x.device - centre;
      radial.z() = 0;
      const Vec3 tangent = Vec3::UnitZ().cross(radial.normalized());
      const Vec3 w = magnet::fieldAxisFromActuatorAxis(x.spin_axis, x.device - x.magnet);  // ch.4 eq 6
      const double off = std::abs(90.0 - std::acos(std::clamp(w.dot(tangent), -1.0, 1.0)) * 180.0 / kPi);
      worst = std::max(worst, off);
      sum += off;
      ++n;
    }
    const auto st = stack.latestPlanner();
    done = !st || !st->active();
    if (getenv("DIAG_CURVED") && !r.empty())
      std::printf("  t %.1f dev [%.1f %.1f] magnet [%.1f %.1f %.1f] axis [%.2f %.2f %.2f] worst so far %.2f cand %d/%d\n",
                  r.back().t, r.back().device.x() * 1e3, r.back().device.y() * 1e3, r.back().magnet.x() * 1e3,
                  r.back().magnet.y() * 1e3, r.back().magnet.z() * 1e3, r.back().spin_axis.x(), r.back().spin_axis.y(),
                  r.back().spin_axis.z(), worst, st ? static_cast<int>(st->feasible()) : -1,
                  st ? static_cast<int>(st->candidates()) : -1);
  }
  const auto last = stack.latest();
  ASSERT_TRUE(last);
  std::printf("curved lumen: ended at [%.1f %.1f %.1f] mm (%.1f mm from the end) after %.1f s, field axis off "
              "perpendicular: mean %.3f max %.3f deg\n",
              last->device.x() * 1e3, last->device.y() * 1e3, last->device.z() * 1e3,
              (last->device - end).norm() * 1e3, last->t, sum / std::max(n, 1), worst);
  EXPECT_TRUE(done) << "the planner did not report the path's end\n" << stack.logs();
  EXPECT_LT((last->device - end).norm(), 0.01);
  EXPECT_LT(worst, 2.0);
}
