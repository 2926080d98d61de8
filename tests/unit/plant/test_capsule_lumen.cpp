// The ch.4 devices in a lumen, through the plant simulator (CVODE) with the commanded actuator magnet: the threaded
// capsule at the fig.6(a) setting (p = [0, 0, -125] mm, 5 rad/s about y; the seed measured 3.4 mm/s, a thread without
// slip gives 5.6 mm/s), its direction and reversal, its spin synchronous with the field, step-out against the
// constant-spin step-out speed of the 1-DOF phase model (rotamag/magnet/device_phase.h, ch.4 eqs 17-18), the sphere
// rolling at r omega without slip on the bore's wall, the fig.8 curved-lumen configuration, and the lumen keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "plant_cameras.h"
#include "rotamag/device/rolling_sphere.h"
#include "rotamag/device/threaded_capsule.h"
#include "rotamag/magnet/device_phase.h"
#include "rotamag/magnet/field_rotation.h"
#include "rotamag/plant/plant_config.h"
#include "rotamag/plant/plant_model.h"
#include "rotamag/plant/plant_simulator.h"

namespace rotamag::plant {
namespace {

const Vec3 kP6a(0, 0, -0.125);  // seed fig.6(a): device relative to the magnet [m]

struct LumenRun {
  double speed_y = 0;        // mean velocity along y over the window [m/s]
  double spin_y = 0;         // mean spin rate about +y [rad/s]
  double max_offset = 0;     // largest distance of the centre from the centreline [m]
  double min_axis_dot = 1;   // smallest |x_b . tangent|
  bool always_on_wall = true;
};

// Spins the commanded magnet at `rate` about its configured axis for `warm` s, then measures over `revolutions`
// actuator revolutions; the magnet follows the device every 0.1 s to hold p (as the seed's arm did, fig.6).
LumenRun spin(const PlantConfig& cfg, double rate, double warm, double revolutions, const Vec3& p_rel) {
  const PlantModel model(cfg);
  PlantSimulator sim(model);
  const Quat q = model.commandedMagnet()->state().orientation;
  const double h = cfg.integration.step;
  Vec3 magnet_pos = sim.device(0).position - p_rel;
  const int n_warm = static_cast<int>(std::lround(warm / h));
  const int n_meas = static_cast<int>(std::lround(revolutions * 2 * kPi / std::abs(rate) / h));
  LumenRun r;
  double angle = 0, prev = 0, y0 = 0, a0 = 0;
  for (int k = 0; k < n_warm + n_meas; ++k) {
    if (k % 100 == 0) magnet_pos = sim.device(0).position - p_rel;
    sim.setMagnetCommand(magnet_pos, q, rate * sim.time(), rate, true);
    sim.step();
    const DeviceSnapshot d = sim.device(0);
    const Vec3 z = d.orientation * Vec3::UnitZ();  // the spin angle about +y: body z in the xz-plane
    const double a = std::atan2(z.x(), z.z());
    double da = a - prev;
    while (da > kPi) da -= 2 * kPi;
    while (da < -kPi) da += 2 * kPi;
    angle += da;
    prev = a;
    if (k + 1 == n_warm) {
      y0 = d.position.y();
      a0 = angle;
    }
    if (k + 1 > n_warm) {
      const device::LumenPoint lp = model.lumen()->closest(d.position);
      r.max_offset = std::max(r.max_offset, lp.distance);
      r.min_axis_dot = std::min(r.min_axis_dot, std::abs((d.orientation * Vec3::UnitX()).dot(lp.tangent)));
      r.always_on_wall = r.always_on_wall && d.outputs.on_floor;
    }
  }
  const double t = n_meas * h;
  r.speed_y = (sim.device(0).position.y() - y0) / t;
  r.spin_y = (angle - a0) / t;
  return r;
}

PlantConfig fig6a() { return loadPlantConfig(configPath("plant_magnet_lumen.yaml")); }

TEST(CapsuleInLumen, Fig6aAdvancesAlongTheLumenAtTheSeedsSpeedAndReversesWithTheSpin) {
  const PlantConfig cfg = fig6a();
  const PlantModel model(cfg);  // kept: the capsule's model lives in it
  const auto& capsule = dynamic_cast<const device::ThreadedCapsuleModel&>(model.device(0));
  const double allowed = capsule.allowedOffset(0.5 * cfg.lumen.bore_diameter);
  const double no_slip = 7e-3 * 5.0 / (2 * kPi);
  const LumenRun fwd = spin(cfg, 5.0, 1.0, 3.0, kP6a);
  const LumenRun back = spin(cfg, -5.0, 1.0, 3.0, kP6a);
  std::printf("[capsule fig.6(a)] +5 rad/s: %.3f mm/s along y, spin %.3f rad/s about +y; -5 rad/s: %.3f mm/s, spin "
              "%.3f rad/s (seed 3.4 mm/s, no slip %.3f mm/s)\n",
              fwd.speed_y * 1e3, fwd.spin_y, back.speed_y * 1e3, back.spin_y, no_slip * 1e3);
  // w_a = +y in the radial position: the field turns about -y, the right-handed capsule travels towards -y.
  EXPECT_LE(fwd.speed_y, -2e-3);
  EXPECT_GE(fwd.speed_y, -no_slip);
  EXPECT_GE(back.speed_y, 2e-3);
  EXPECT_LE(back.speed_y, no_slip);
  EXPECT_NEAR(back.speed_y, -fwd.speed_y, 0.02 * std::abs(fwd.speed_y));
  // Synchronous: one capsule turn per actuator turn (eq 17 averages to omega_a over a revolution).
  EXPECT_NEAR(fwd.spin_y, -5.0, 0.01 * 5.0);
  EXPECT_NEAR(back.spin_y, 5.0, 0.01 * 5.0);
  // The speed is the thread's advance at that spin (F_a = 0 below the magnet).
  EXPECT_NEAR(fwd.speed_y, capsule.advancePerRadian() * fwd.spin_y, 0.01 * std::abs(fwd.speed_y));
  // Contact: on the wall throughout, never outside the allowed tube, the axis on the lumen's tangent.
  for (const LumenRun* r : {&fwd, &back}) {
    EXPECT_TRUE(r->always_on_wall);
    EXPECT_LE(r->max_offset, allowed + 1e-6);
    EXPECT_GE(r->min_axis_dot, std::cos(1e-3));
  }
}

TEST(CapsuleInLumen, StepOutEmergesAtTheConstantSpinStepOutSpeedOfTheTorqueDragBalance) {
  // Load-independent friction (load_fraction 0) so that c is the file's at every instant: the 1-DOF phase model of
  // rotamag/magnet/device_phase.h (c dphi/dt = (m_d x B) . w_h, ch.4 eqs 17-18) predicts the step-out speed.
  PlantConfig cfg = fig6a();
  cfg.devices[0].spec.friction_load_fraction = 0.0;
  magnet::ConstantSpinSetup s;
  s.p = kP6a;
  s.w_a = Vec3::UnitY();
  s.m_a_norm = 12.7;
  s.m_d_norm = cfg.devices[0].spec.moment;
  s.c = cfg.devices[0].spec.rotational_drag;
  const double so = magnet::constantSpinStepOutSpeed(s);
  const double eq20 = magnet::maxSyncActuatorSpeed(s.m_d_norm, s.c, s.m_a_norm, s.w_a, s.p);
  const LumenRun below = spin(cfg, 0.95 * so, 1.0, 6.0, kP6a);
  const LumenRun above = spin(cfg, 1.05 * so, 1.0, 6.0, kP6a);
  std::printf("[capsule step-out] constant-spin step-out %.3f rad/s (eq 20 sync bound %.3f); at 0.95x: spin %.3f "
              "rad/s, %.3f mm/s; at 1.05x: spin %.3f rad/s, %.3f mm/s\n",
              so, eq20, below.spin_y, below.speed_y * 1e3, above.spin_y, above.speed_y * 1e3);
  EXPECT_GT(so, eq20);  // eq 20 is the conservative bound (it assumes the weakest field at the fastest field rate)
  EXPECT_NEAR(below.spin_y, -0.95 * so, 0.01 * so);  // synchronous
  EXPECT_GT(above.spin_y, -0.8 * 1.05 * so);           // slips behind the field
  EXPECT_GT(above.speed_y, 0.8 * below.speed_y);       // and advances slower (speeds are negative: towards -y)
}

TEST(CapsuleInLumen, Fig6bAnd6cTheAxialMagneticForceHindersAndHelps) {
  // Seed fig.6(b), (c): |p| = 125 mm, 5 rad/s, w_a from eq 5 for w_h = [0, -1, 0]: [0, 0, -1] at p = [0, -72.2, -102]
  // mm (the text of sec.III-A prints [0, 0, 1]; eq 5 and sec.III-B give -1), [0, 0, 1] at p = [0, 72.2, -102] mm.
  // The seed measured 1.5 and 4.3 mm/s (3.4 mm/s radially): the magnet trailing the capsule pulls it back, the magnet
  // ahead pulls it on. An independent check of the file's axial resistance (calibrated on the mean of both changes).
  auto at = [](const Vec3& p, double w_az) {
    PlantConfig cfg = fig6a();
    cfg.field_sources[0].magnet.spin_axis = Vec3(0, 0, w_az);
    cfg.field_sources[0].magnet.moment_direction = Vec3::UnitX();
    const Vec3 u = p.normalized(), wh(0, -1, 0);
    const Vec3 wa = ((3 * u * u.transpose() - Mat3::Identity()) * wh).normalized();  // ch.4 eq 5
    EXPECT_LT((wa - Vec3(0, 0, w_az)).norm(), 2e-3);
    return spin(cfg, 5.0, 1.0, 3.0, p);
  };
  const LumenRun b = at(Vec3(0, -0.0722, -0.102), -1.0);
  const LumenRun c = at(Vec3(0, 0.0722, -0.102), 1.0);
  const LumenRun a = spin(fig6a(), 5.0, 1.0, 3.0, kP6a);
  std::printf("[capsule fig.6] (a) %.2f mm/s, (b) %.2f mm/s, (c) %.2f mm/s towards -y (seed 3.4, 1.5, 4.3)\n",
              -a.speed_y * 1e3, -b.speed_y * 1e3, -c.speed_y * 1e3);
  EXPECT_NEAR(b.spin_y, -5.0, 0.05);  // synchronous in both
  EXPECT_NEAR(c.spin_y, -5.0, 0.05);
  EXPECT_LT(-b.speed_y, -a.speed_y);
  EXPECT_GT(-c.speed_y, -a.speed_y);
  EXPECT_NEAR(-b.speed_y, 1.5e-3, 1.0e-3);  // the seed's, within the asymmetry the linear model cannot have
  EXPECT_NEAR(-c.speed_y, 4.3e-3, 1.0e-3);
}

TEST(SphereInLumen, RollsAtROmegaWithoutSlipOnTheBottomOfTheBore) {
  PlantConfig cfg = fig6a();
  cfg.devices[0].spec = loadDeviceSpec(configPath("devices/rolling_sphere.yaml"));
  const double r = cfg.devices[0].spec.sphere_radius, bore = 0.5 * cfg.lumen.bore_diameter;
  cfg.devices[0].initial_position = Vec3(0, 0, -(bore - r));
  cfg.devices[0].initial_axis = Vec3::UnitX();
  cfg.field_sources[0].magnet.spin_axis = Vec3::UnitX();  // w_a = +x: the field turns about -x, rolling along +y
  cfg.field_sources[0].state.orientation = Quat::Identity();  // holder frame = world
  const Vec3 p(0, 0, -0.15);
  cfg.field_sources[0].state.position = cfg.devices[0].initial_position - p;
  const PlantModel model(cfg);
  PlantSimulator sim(model);
  const Quat q = model.commandedMagnet()->state().orientation;
  const double rate = 1.0, h = cfg.integration.step;
  double worst_slip = 0, max_offset = 0;
  bool on_wall = true;
  double y0 = 0;
  const int n_warm = 1000, n_meas = static_cast<int>(std::lround(2 * 2 * kPi / rate / h));
  for (int k = 0; k < n_warm + n_meas; ++k) {
    sim.setMagnetCommand(cfg.field_sources[0].state.position + Vec3(0, sim.device(0).position.y(), 0), q,
                         rate * sim.time(), rate, true);
    if (k % 100 != 0) sim.setMagnetCommand(sim.magnet().state.position, q, rate * sim.time(), rate, true);
    sim.step();
    const DeviceSnapshot d = sim.device(0);
    if (k + 1 == n_warm) y0 = d.position.y();
    if (k + 1 <= n_warm) continue;
    // No slip at the contact (the bottom, n = +z): v = r omega x n.
    const Vec3 v = d.outputs.velocity, w = d.outputs.angular_velocity;
    worst_slip = std::max(worst_slip, (v - r * w.cross(Vec3::UnitZ())).norm() / std::max(v.norm(), 1e-12));
    max_offset = std::max(max_offset, model.lumen()->closest(d.position).distance);
    on_wall = on_wall && d.outputs.on_floor;
  }
  const double speed = (sim.device(0).position.y() - y0) / (n_meas * h);
  std::printf("[sphere in lumen] %.3f mm/s at 1 rad/s (r omega = %.3f mm/s), worst relative slip %.2e\n", speed * 1e3,
              r * rate * 1e3, worst_slip);
  EXPECT_NEAR(speed, r * rate, 0.01 * r * rate);  // synchronous: r omega_a on average over whole revolutions
  EXPECT_LT(worst_slip, 1e-3);                    // (the penetration correction is the only vertical motion)
  EXPECT_TRUE(on_wall);
  EXPECT_LE(max_offset, bore - r + 1e-6);
}

TEST(CurvedLumen, Fig8ConfigStartsWithTheFieldAxisPerpendicularToTheLumenAndTheSphereRollsAlongIt) {
  const PlantConfig cfg = loadPlantConfig(configPath("plant_magnet_curved_lumen.yaml"));
  ASSERT_TRUE(cfg.lumen.present);
  ASSERT_EQ(cfg.lumen.kind, LumenConfig::Kind::kArc);
  const PlantModel model(cfg);
  const Vec3 dev = cfg.devices[0].initial_position;
  const field::RotatingDipoleSource& mag = *model.commandedMagnet();
  const Vec3 p = dev - mag.state().position;
  EXPECT_NEAR(p.norm(), 0.150, 1e-6);  // |p| = 150 mm (fig.8)
  // Field axis at the sphere (ch.4 eq 6, H^-1 = (H - I)/2): perpendicular to the lumen, and the rolling one (-x).
  const Vec3 u = p.normalized(), wa = mag.spinAxis();
  const Mat3 H = 3 * u * u.transpose() - Mat3::Identity();
  const Vec3 wh = (0.5 * (H - Mat3::Identity()) * wa).normalized();
  const Vec3 t = model.lumen()->closest(dev).tangent;
  EXPECT_LT(std::abs(wh.dot(t)), std::sin(kPi / 90));  // within 2 degrees of perpendicular
  EXPECT_LT((wh - Vec3(-1, 0, 0)).norm(), 1e-6);
  EXPECT_LT((wa - Vec3(-1, 0, 1).normalized()).norm(), 1e-6);  // fig.8(a)
  // The magnet held there spinning slowly (0.25 rad/s, fig.7-8): the sphere rolls along the lumen (+y), in the bore.
  PlantSimulator sim(model);
  const Quat q = mag.state().orientation;
  const double rate = 0.25;
  double max_offset = 0;
  for (int k = 0; k < 4000; ++k) {
    sim.setMagnetCommand(mag.state().position, q, rate * sim.time(), rate, true);
    sim.step();
    max_offset = std::max(max_offset, model.lumen()->closest(sim.device(0).position).distance);
  }
  const double r = cfg.devices[0].spec.sphere_radius;
  const Vec3 moved = sim.device(0).position - dev;
  std::printf("[fig.8 start] moved %.3f mm along y in 4 s (r omega t = %.3f mm)\n", moved.y() * 1e3, r * rate * 4e3);
  EXPECT_GT(moved.y(), 0.8 * r * rate * 4.0);
  EXPECT_LT(moved.y(), 1.1 * r * rate * 4.0);
  EXPECT_LE(max_offset, 0.5 * cfg.lumen.bore_diameter - r + 1e-6);
}

TEST(CapsuleInLumen, TheRendererDrawsTheCapsulesBodyFromItsDescription) {
  // The plant's cameras draw what the localization expects (camera::deviceGeometry): the capsule's outline over
  // the thread crests, with rounded ends, end to end as in the file.
  const PlantConfig cfg = fig6a();
  const camera::DeviceGeometry g = renderGeometry(cfg.devices[0].spec);
  EXPECT_NO_THROW(g.validate());
  EXPECT_EQ(g.shape, camera::BodyShape::kCapsule);
  EXPECT_DOUBLE_EQ(g.body_radius, 0.5 * cfg.devices[0].spec.capsule_diameter);
  EXPECT_NEAR(g.body_length + 2 * g.body_radius, cfg.devices[0].spec.capsule_length, 1e-12);
  EXPECT_NO_THROW(loadPlantCameras(cfg));  // the plant starts with a capsule (no rig configured)
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& yaml_name, const std::string& text) {
  try {
    loadPlantConfig(writeTemp(yaml_name, text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantLumenConfig, LumenKeysAreValidatedAndTheCapsuleNeedsOne) {
  const std::string capsule = "devices:\n  - file: " + configPath("devices/threaded_capsule.yaml") +
                              "\n    initial_position: [0, 0, -1.1e-3]\n    initial_axis: [0, 1, 0]\n";
  const std::string lumen = "lumen:\n  bore_diameter: 22.2e-3\n  polyline: [[0, 0.1, 0], [0, -0.1, 0]]\n";
  EXPECT_EQ(errorOf("lumen_ok.yaml", lumen + capsule), "");
  auto has = [](const std::string& e, const std::string& what) { return e.find(what) != std::string::npos; };
  EXPECT_TRUE(has(errorOf("lumen_none.yaml", capsule), "moves only in a lumen"));
  EXPECT_TRUE(has(errorOf("lumen_key.yaml", "lumen:\n  bore: 0.02\n  polyline: [[0, 0, 0], [0, 1, 0]]\n" + capsule),
                  "bore"));
  EXPECT_TRUE(has(errorOf("lumen_both.yaml", lumen + "floor: {height: 0}\n" + capsule), "lumen"));
  EXPECT_TRUE(has(errorOf("lumen_two.yaml",
                          "lumen:\n  polyline: [[0, 0, 0], [0, 1, 0]]\n  arc: {centre: [0, 0, 0], radius: 0.2, "
                          "normal: [0, 0, 1], start_direction: [1, 0, 0], sweep: 1}\n" +
                              capsule),
                  "either"));
  EXPECT_TRUE(has(errorOf("lumen_pts.yaml", "lumen:\n  polyline: [[0, 0, 0], [0, 0, 0]]\n" + capsule), "coincide"));
  EXPECT_TRUE(has(errorOf("lumen_arc.yaml",
                          "lumen:\n  arc: {centre: [0, 0, 0], radius: 0.005, normal: [0, 0, 1], start_direction: "
                          "[1, 0, 0], sweep: 1}\n" + capsule),
                  "lumen"));
  std::string outside = capsule;
  outside.replace(outside.find("-1.1e-3"), 7, "-3.0e-3");
  EXPECT_TRUE(has(errorOf("lumen_out.yaml", lumen + outside), "starts outside the lumen"));
  std::string across = capsule;
  across.replace(across.find("[0, 1, 0]"), 9, "[1, 0, 0]");
  EXPECT_TRUE(has(errorOf("lumen_axis.yaml", lumen + across), "initial_axis"));
}

}  // namespace
}  // namespace rotamag::plant
