#pragma once
// Seed ch.2 sec.4.4: sensitivity of open-loop velocity control to the planner's viscosity, and the open-loop
// plant runs behind it (docs/physics.md, "Sensitivity to the planner's viscosity (ch. 2 sec. 4.4)").
//
// The seed's passage: "Simple sensitivity analysis when commanding the swimmer to obtain a velocity of 30 deg above
// horizontal at 0.1 mm/s (as is the case shown in Fig. 7a) shows that altering the parameters d11 and d22 (near
// the values obtained in Section 4.3) by overpredicting viscosity by 15% induces the microrobot to swim at an
// angle 10% less than desired above horizontal and with magnitude 17% less than desired. Underpredicting viscosity
// by 15% causes the microrobot to swim at an angle 10% more than desired above horizontal with magnitude 23%
// greater than desired."
//
// Reading (reproduced to < 1.1 points by `algebraic` below): only d11, d22 are varied (E = -A^-1 B does not
// depend on eta); the planner's viscosity is eta_planner = (1 +- 0.15) eta_true, so the planner's d = d_true /
// (1 +- 0.15); the true swimmer follows eq 54 with sec.4.3's d11 = 1/0.42, d22 = 1/4.4, e11 = 3.9e-5/0.42 and the
// gross weight 8.7e-5 N. "Angle 10% less" is per cent of the commanded 30 deg (27 deg), not 10 points: the same
// convention as fig.7's caption (20 deg for 30 deg commanded = "33% error in direction").
//
// Header-only, used by services/plant_sim/sensitivity (rotamag-sensitivity) and tests/unit/plant/test_sensitivity_sec44.cpp.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "rotamag/config/coil_config.h"
#include "rotamag/control/velocity_control.h"
#include "rotamag/plant/plant_config.h"
#include "rotamag/plant/plant_model.h"
#include "rotamag/plant/plant_simulator.h"

namespace rotamag::sensitivity {

// Seed ch.2 sec.4.3 and sec.4.4.
constexpr double kSeedA11 = 0.42;          // [N s/m]
constexpr double kSeedA22 = 4.4;           // [N s/m]
constexpr double kSeedB11 = -3.9e-5;       // [N s]
constexpr double kSeedWeight = 8.7e-5;     // [N] gross (m g, no buoyancy)
constexpr double kCommandSpeed = 1e-4;     // [m/s] fig.7a: 0.1 mm/s
constexpr double kCommandElevationDeg = 30.0;  // above horizontal
constexpr double kViscosityError = 0.15;   // planner's viscosity 15 % over / under the truth
constexpr double kFieldMagnitude = 8e-3;   // [T] the project's default for the seed swimmer (docs/decisions.md)

// The seed's printed figures: (elevation change [% of 30 deg], speed change [%]).
struct SeedFigure {
  double viscosity_ratio;  // eta_planner / eta_true
  double elevation_pct;
  double speed_pct;
};
constexpr SeedFigure kSeedOver{1.0 + kViscosityError, -10.0, -17.0};
constexpr SeedFigure kSeedUnder{1.0 - kViscosityError, +10.0, +23.0};

inline Vec3 gravityDirection() { return Vec3(0.0, 0.0, -1.0); }

// Fig.7a's command: 0.1 mm/s, 30 deg above horizontal, along world +x.
inline Vec3 commandVelocity() {
  const double el = kCommandElevationDeg * kPi / 180.0;
  return kCommandSpeed * Vec3(std::cos(el), 0.0, std::sin(el));
}

inline HelicalMobility seedMobility() { return HelicalMobility::fromResistance(kSeedA11, kSeedA22, kSeedB11); }

// The planner's mobility when it assumes viscosity ratio * eta_true: D ~ 1/eta, E invariant (sec.4.4).
inline HelicalMobility plannerMobility(const HelicalMobility& truth, double viscosity_ratio) {
  HelicalMobility m = truth;
  m.d11 /= viscosity_ratio;
  m.d22 /= viscosity_ratio;
  return m;
}

struct Achieved {
  Vec3 velocity = Vec3::Zero();
  double elevation_deg = 0;  // above horizontal
  double speed = 0;          // [m/s]
  double elevationChangePct() const { return (elevation_deg / kCommandElevationDeg - 1.0) * 100.0; }
  double speedChangePct() const { return (speed / kCommandSpeed - 1.0) * 100.0; }
};

inline Achieved achievedFrom(const Vec3& v) {
  Achieved a;
  a.velocity = v;
  a.speed = v.norm();
  const Vec3 g = gravityDirection();
  a.elevation_deg = std::atan2(-v.dot(g), (v - v.dot(g) * g).norm()) * 180.0 / kPi;
  return a;
}

// (i) Algebra: the planner solves eq 54 with the wrong d's; the true swimmer follows eq 54 with the true ones.
inline Achieved algebraic(const HelicalMobility& truth, double weight, double viscosity_ratio) {
  const HelicalVelocitySolution s =
      solveHelicalVelocity(commandVelocity(), gravityDirection(), weight, plannerMobility(truth, viscosity_ratio));
  return achievedFrom(helicalVelocity(s.axis, s.omega, gravityDirection(), weight, truth));
}

// ---- plant ----------------------------------------------------------------------------------------------------

// The shipped plant.yaml (fluid, gravity, coils, amplifiers, integration) with its devices replaced by `spec` at
// the origin, no cameras. buoyancy = false: the seed's assumption f = m g with |f| = gross_weight (fluid density
// 0, mass = gross_weight / g; the device file's volume must stay > 0 and is then irrelevant).
inline plant::PlantConfig plantWith(const plant::DeviceSpec& spec, bool buoyancy, double gross_weight = kSeedWeight) {
  plant::PlantConfig cfg = plant::loadPlantConfig(configPath("plant.yaml"));
  cfg.cameras_file.clear();
  cfg.devices.resize(1);
  cfg.devices[0].spec = spec;
  cfg.devices[0].file = spec.source_file;
  cfg.devices[0].initial_position = Vec3::Zero();
  cfg.devices[0].initial_axis = Vec3::UnitZ();
  cfg.devices[0].initial_roll = 0.0;
  if (!buoyancy) {
    cfg.fluid.density = 0.0;
    cfg.devices[0].spec.mass = gross_weight / cfg.gravity.norm();
  }
  plant::validate(cfg);
  return cfg;
}

struct OpenLoopRun {
  Vec3 velocity = Vec3::Zero();   // mean velocity of O_h over the window (whole field periods) [m/s]
  double spin_rate = 0;           // mean rotation rate of the dipole about x~ over the window [rad/s]
  double max_axis_error = 0;      // max angle between x_h and x~ over the window [rad]
  double mean_axis_error = 0;     // mean of that angle [rad]
  double final_axis_error = 0;    // at the end of the window [rad]
  double net_weight = 0;          // |(m - rho V) g| of the plant's device [N]
  Achieved achieved() const { return achievedFrom(velocity); }
};

// Open loop, no DDS: the coil currents that make B(t) = |B| (u cos(Omega t) + w sin(Omega t)), w = x~ x u, at the
// workspace centre (the coil model's centre calibration, with dB/dt as the current rate, as the drive commands),
// the swimmer starting on the steady-state pose (x_h = x~, its dipole along u). `settle_periods` of transients,
// then the mean velocity over `window_periods` whole periods. omega > 0.
// initial_tilt [rad] > 0 starts x_h that far from x~ instead (tilted towards the horizontal direction normal to x~,
// or world x if x~ is vertical), to test that x_h converges on x~ (seed ch.2 sec.5 (ii)).
inline OpenLoopRun runOpenLoop(plant::PlantConfig cfg, const Vec3& axis_in, double omega, double field_magnitude,
                               double settle_periods, int window_periods, double initial_tilt = 0.0) {
  const Vec3 axis = axis_in.normalized();
  cfg.devices.resize(1);
  cfg.devices[0].initial_axis = axis;
  if (initial_tilt != 0.0) {
    Vec3 side = axis.cross(Vec3::UnitZ());
    if (side.norm() < 1e-6) side = Vec3::UnitY();
    cfg.devices[0].initial_axis = Eigen::AngleAxisd(initial_tilt, side.normalized()) * axis;
  }
  const plant::PlantModel model(cfg);
  const device::HelicalSwimmerModel& d = model.swimmer(0);
  plant::PlantSimulator sim(model);
  const Mat3 amp_per_tesla = model.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse();

  // u: the initial dipole direction (normal to x~ since the dipole is normal to x_h = x~).
  const Vec3 m0 = sim.device(0).orientation * d.dipole;
  const Vec3 u = (m0 - m0.dot(axis) * axis).normalized();
  const Vec3 w = axis.cross(u);
  auto command = [&]() {
    const double t = sim.time();
    const double c = std::cos(omega * t), s = std::sin(omega * t);
    const Vec3 b = field_magnitude * (c * u + s * w);
    const Vec3 db = field_magnitude * omega * (-s * u + c * w);
    sim.setCommand(amp_per_tesla * b, amp_per_tesla * db, true);
    sim.step();
  };
  const double period = 2.0 * kPi / omega;
  const double dt = cfg.integration.step;
  const long settle_steps = std::lround(settle_periods * period / dt);
  for (long k = 0; k < settle_steps; ++k) command();

  OpenLoopRun r;
  r.net_weight = d.net_weight.norm();
  auto axisError = [&](const plant::DeviceSnapshot& s) {
    const Vec3 xh = s.orientation * Vec3::UnitX();
    return std::atan2(xh.cross(axis).norm(), xh.dot(axis));
  };
  auto dipoleAngle = [&](const plant::DeviceSnapshot& s) {
    const Vec3 m = s.orientation * d.dipole;
    return std::atan2(m.dot(w), m.dot(u));
  };
  plant::DeviceSnapshot s = sim.device(0);
  const Vec3 p0 = s.position;
  const double t0 = sim.time();
  double prev = dipoleAngle(s), turned = 0.0, err_sum = 0.0;
  const long window_steps = std::lround(window_periods * period / dt);
  for (long k = 0; k < window_steps; ++k) {
    command();
    s = sim.device(0);
    const double a = dipoleAngle(s);
    double da = a - prev;
    while (da > kPi) da -= 2 * kPi;
    while (da < -kPi) da += 2 * kPi;
    turned += da;
    prev = a;
    const double e = axisError(s);
    r.max_axis_error = std::max(r.max_axis_error, e);
    err_sum += e;
  }
  const double span = sim.time() - t0;
  r.velocity = (s.position - p0) / span;
  r.spin_rate = turned / span;
  r.mean_axis_error = err_sum / static_cast<double>(window_steps);
  r.final_axis_error = axisError(s);
  return r;
}

// The planner's calibration of a plant device (what `rotamag calibrate model` writes): eqs 40-41 from the full
// matrices, the net weight, the step-out rate at the given field.
struct PlannerNumbers {
  HelicalMobility mobility;
  double weight = 0;            // net [N]
  double hover_omega = 0;       // d11 W / e11 [rad/s]
  double step_out = 0;          // m |B| / c_eff [rad/s]
  double sinking_axial = 0;     // d11 W [m/s]
  double sinking_broadside = 0; // d22 W [m/s]
};

inline PlannerNumbers plannerNumbers(const plant::PlantConfig& cfg, double field_magnitude) {
  const device::HelicalSwimmerModel d = device::HelicalSwimmerModel::make(cfg.devices[0].spec, cfg.fluid, cfg.gravity);
  PlannerNumbers n;
  n.mobility = d.helicalMobility();
  n.weight = d.net_weight.norm();
  n.hover_omega = n.mobility.d11 * n.weight / n.mobility.e11;
  n.step_out = d.stepOutRate(field_magnitude);
  n.sinking_axial = n.mobility.d11 * n.weight;
  n.sinking_broadside = n.mobility.d22 * n.weight;
  return n;
}

}  // namespace rotamag::sensitivity
