// The "2.23 Hz" question (docs/decisions.md, docs/physics.md sec.8) and the swimmer family of deploy/config/devices.
//
// Seed ch.2 sec.4.3: "the rotational speed necessary to balance the gravitational force was found to be 2.23 Hz
// making b11 = -3.9e-5 N s". At hover (v = 0, eq 35) |f| = |b11| Omega, i.e. Omega_hover = d11 W / e11 with
// e11 = -b11/a11, W = 8.7e-5 N. The two readings: 2.23 rad/s (b11 = -3.90e-5 N s, what the seed computed; the
// project's default, devices/swimmer_measured.yaml) and 2.23 Hz = 14.01 rad/s (b11 = -6.21e-6 N s,
// devices/swimmer_measured_hz.yaml). "Stable" (seed ch.2 sec.5 (ii)): x_h within 5 deg of the field's rotation
// axis x~ in steady hover and in steady horizontal flight (0.1 mm/s) with the planner's solution at the device's
// own planner calibration (eqs 40-41 from the plant's matrices, net weight, 8 mT) applied as the field, open loop.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "sensitivity_sec44.h"

namespace rotamag::plant {
namespace {

using sensitivity::OpenLoopRun;
using sensitivity::PlannerNumbers;
using sensitivity::plannerNumbers;
using sensitivity::plantWith;
using sensitivity::runOpenLoop;

constexpr double kField = 8e-3;          // [T] the planner's field for the seed swimmer (docs/decisions.md)
constexpr double kStableDeg = 5.0;       // x_h within 5 deg of x~
constexpr double kSeedHover = 2.23;      // the seed's number (rad/s or Hz)
constexpr double kSeedGrossWeight = 8.7e-5;  // [N]
constexpr double kDeg = 180.0 / kPi;

DeviceSpec load(const std::string& file) { return loadDeviceSpec(configPath("devices/" + file)); }

// b11 from the seed's hover: |f| = -b11 Omega at v = 0 (eq 35 with the sec.4.3 shortcut).
double b11FromHover(double omega_rad_s) { return -kSeedGrossWeight / omega_rad_s; }

TEST(MeasuredReadings, DeviceFilesCarryTheTwoReadings) {
  const DeviceSpec rad = load("swimmer_measured.yaml");
  const DeviceSpec hz = load("swimmer_measured_hz.yaml");
  for (const DeviceSpec* s : {&rad, &hz}) {
    EXPECT_EQ(s->resistance_model, ResistanceModel::kMeasured);
    EXPECT_DOUBLE_EQ(s->measured.a11, 0.42);
    EXPECT_DOUBLE_EQ(s->measured.a22, 4.4);
    EXPECT_DOUBLE_EQ(s->measured.viscosity, 2.5);
  }
  // The default reading (the seed's own arithmetic, printed b11 = -3.9e-5) and the literal one.
  EXPECT_NEAR(rad.measured.b11, b11FromHover(kSeedHover), 1e-4 * std::abs(b11FromHover(kSeedHover)));
  EXPECT_NEAR(rad.measured.b11, -3.9e-5, 0.005 * 3.9e-5);
  EXPECT_NEAR(hz.measured.b11, b11FromHover(2.0 * kPi * kSeedHover), 1e-4 * std::abs(b11FromHover(2 * kPi * kSeedHover)));
  // Round trip through the planner's algebra (sec.4.3: d11 = 1/a11, e11 = -b11/a11): hover at 2.23 rad/s resp. Hz.
  for (const auto& [spec, omega] : {std::pair{&rad, kSeedHover}, std::pair{&hz, 2 * kPi * kSeedHover}}) {
    const HelicalMobility m = HelicalMobility::fromResistance(spec->measured.a11, spec->measured.a22, spec->measured.b11);
    const HelicalVelocitySolution s = solveHelicalVelocity(Vec3::Zero(), Vec3(0, 0, -1), kSeedGrossWeight, m);
    EXPECT_NEAR(s.omega, omega, 2e-4 * omega);
    EXPECT_NEAR(m.d11 * kSeedGrossWeight / m.e11, omega, 2e-4 * omega);
  }
  // Geometry, magnet and mass as the RFT seed swimmer: only the resistance model differs.
  const DeviceSpec rft = load("swimmer.yaml");
  for (const DeviceSpec* s : {&rad, &hz}) {
    EXPECT_EQ(s->turns, rft.turns);
    EXPECT_EQ(s->helix_radius, rft.helix_radius);
    EXPECT_EQ(s->pitch, rft.pitch);
    EXPECT_EQ(s->filament_radius, rft.filament_radius);
    EXPECT_EQ(s->head_radius, rft.head_radius);
    EXPECT_EQ(s->head_offset, rft.head_offset);
    EXPECT_EQ(s->moment, rft.moment);
    EXPECT_EQ(s->mass, rft.mass);
    EXPECT_EQ(s->volume, rft.volume);
  }
}

struct Flight {
  OpenLoopRun from_axis;    // started on x~
  OpenLoopRun from_tilt;    // started 30 deg off x~
  double omega = 0;
};

// The planner's (x~, Omega) for `velocity` from the device's own calibration, flown open loop in the shipped plant
// (with buoyancy).
Flight fly(const std::string& file, const Vec3& velocity) {
  const PlantConfig cfg = plantWith(load(file), true);
  const PlannerNumbers n = plannerNumbers(cfg, kField);
  const HelicalVelocitySolution s = solveHelicalVelocity(velocity, cfg.gravity, n.weight, n.mobility);
  Flight f;
  f.omega = s.omega;
  EXPECT_LT(s.omega, 0.95 * n.step_out);
  f.from_axis = runOpenLoop(cfg, s.axis, s.omega, kField, 2.0, 3);
  f.from_tilt = runOpenLoop(cfg, s.axis, s.omega, kField, 3.0, 1, 30.0 / kDeg);
  std::cout << file << " v = " << velocity.transpose() * 1e3 << " mm/s: Omega " << s.omega << " rad/s; on x~: |x_h, x~| max "
            << f.from_axis.max_axis_error * kDeg << " deg, mean " << f.from_axis.mean_axis_error * kDeg
            << " deg, v " << f.from_axis.velocity.transpose() * 1e3 << " mm/s; from 30 deg: after 3 periods "
            << f.from_tilt.max_axis_error * kDeg << " deg max over the 4th\n";
  return f;
}

void expectStable(const Flight& f, const Vec3& velocity, double sinking_speed) {
  EXPECT_NEAR(f.from_axis.spin_rate, f.omega, 1e-3 * f.omega);  // synchronous
  EXPECT_LT(f.from_axis.max_axis_error * kDeg, kStableDeg);
  EXPECT_LT(f.from_tilt.max_axis_error * kDeg, kStableDeg);      // converges on x~ (seed sec.5 (ii))
  // and the velocity is the command (eq 54 holds when the axis does).
  EXPECT_LT((f.from_axis.velocity - velocity).norm(), 0.02 * (velocity.norm() + sinking_speed));
}

double sinkingSpeed(const std::string& file) {
  return plannerNumbers(plantWith(load(file), true), kField).sinking_axial;
}

TEST(MeasuredReadings, RadReadingIsStableInHoverAndHorizontalFlight) {
  const std::string file = "swimmer_measured.yaml";
  const double sink = sinkingSpeed(file);
  expectStable(fly(file, Vec3::Zero()), Vec3::Zero(), sink);
  expectStable(fly(file, Vec3(1e-4, 0, 0)), Vec3(1e-4, 0, 0), sink);
}

TEST(MeasuredReadings, HzReadingIsStableInHoverAndHorizontalFlight) {
  const std::string file = "swimmer_measured_hz.yaml";
  const double sink = sinkingSpeed(file);
  expectStable(fly(file, Vec3::Zero()), Vec3::Zero(), sink);
  expectStable(fly(file, Vec3(1e-4, 0, 0)), Vec3(1e-4, 0, 0), sink);
}

// ---- the family: swimmer.yaml (RFT), swimmer_measured.yaml, swimmer_measured_hz.yaml, swimmer_half.yaml --------

TEST(SwimmerFamily, HalfSizeIsTheSeedGeometryHalved) {
  const DeviceSpec full = load("swimmer.yaml");
  const DeviceSpec half = load("swimmer_half.yaml");
  EXPECT_EQ(half.resistance_model, ResistanceModel::kRft);
  EXPECT_EQ(half.turns, full.turns);
  EXPECT_NEAR(half.helix_radius, 0.5 * full.helix_radius, 1e-12 * full.helix_radius);
  EXPECT_NEAR(half.pitch, 0.5 * full.pitch, 1e-12 * full.pitch);
  EXPECT_NEAR(half.filament_radius, 0.5 * full.filament_radius, 1e-12 * full.filament_radius);
  EXPECT_NEAR(half.head_radius, 0.5 * full.head_radius, 1e-12 * full.head_radius);
  EXPECT_NEAR(half.head_offset, 0.5 * full.head_offset, 1e-12 * std::abs(full.head_offset));
  EXPECT_NEAR(half.moment, full.moment / 8, 1e-9 * full.moment);  // Br V / mu0, V x 1/8
  EXPECT_NEAR(half.mass, full.mass / 8, 1e-12 * full.mass);
  EXPECT_NEAR(half.volume, full.volume / 8, 1e-12 * full.volume);
  EXPECT_EQ(half.dipole_direction, full.dipole_direction);

  // Stokes/RFT scaling at a fixed fluid (every length x 1/2): d x 2, e11 x 1/2, W x 1/8, hover Omega x 1/2, the
  // step-out m|B|/c_eff unchanged, free-sinking speeds x 1/4.
  const PlannerNumbers nf = plannerNumbers(plantWith(full, true), kField);
  const PlannerNumbers nh = plannerNumbers(plantWith(half, true), kField);
  EXPECT_NEAR(nh.mobility.d11, 2 * nf.mobility.d11, 1e-9 * nf.mobility.d11);
  EXPECT_NEAR(nh.mobility.d22, 2 * nf.mobility.d22, 1e-9 * nf.mobility.d22);
  EXPECT_NEAR(nh.mobility.e11, 0.5 * nf.mobility.e11, 1e-9 * nf.mobility.e11);
  EXPECT_NEAR(nh.weight, nf.weight / 8, 1e-9 * nf.weight);
  EXPECT_NEAR(nh.hover_omega, 0.5 * nf.hover_omega, 1e-9 * nf.hover_omega);
  EXPECT_NEAR(nh.step_out, nf.step_out, 1e-9 * nf.step_out);
  EXPECT_NEAR(nh.sinking_axial, nf.sinking_axial / 4, 1e-9 * nf.sinking_axial);
}

// Each member loads, builds a plant, and hovers under the ch.2 solution (v = 0: x~ up, Omega = d11 W / e11) at its
// own planner calibration: synchronous, axis within 5 deg, residual drift < 1 % of its free-sinking speed d11 W.
TEST(SwimmerFamily, EveryMemberHoversUnderTheCh2Solution) {
  const std::vector<std::string> family = {"swimmer.yaml", "swimmer_measured.yaml", "swimmer_measured_hz.yaml",
                                           "swimmer_half.yaml"};
  std::vector<std::string> ids;
  for (const std::string& file : family) {
    const DeviceSpec spec = load(file);
    for (const std::string& id : ids) EXPECT_NE(spec.device_id, id) << file;
    ids.push_back(spec.device_id);
    const PlantConfig cfg = plantWith(spec, true);
    const PlannerNumbers n = plannerNumbers(cfg, kField);
    const HelicalVelocitySolution s = solveHelicalVelocity(Vec3::Zero(), cfg.gravity, n.weight, n.mobility);
    EXPECT_NEAR(s.omega, n.hover_omega, 1e-9 * n.hover_omega);
    EXPECT_GT(s.axis.z(), 1.0 - 1e-12);  // straight up
    const OpenLoopRun r = runOpenLoop(cfg, s.axis, s.omega, kField, 2.0, 2);
    std::cout << file << " (" << spec.device_id << "): d11 " << n.mobility.d11 << " d22 " << n.mobility.d22
              << " m/(N s), e11 " << n.mobility.e11 << " m, W " << n.weight << " N, hover " << n.hover_omega
              << " rad/s, step-out at 8 mT " << n.step_out << " rad/s, d11 W " << n.sinking_axial * 1e3
              << " mm/s, d22 W " << n.sinking_broadside * 1e3 << " mm/s; plant drift " << r.velocity.norm() * 1e3
              << " mm/s, axis " << r.max_axis_error * kDeg << " deg\n";
    EXPECT_NEAR(r.spin_rate, s.omega, 1e-3 * s.omega) << file;
    EXPECT_LT(r.max_axis_error * kDeg, kStableDeg) << file;
    EXPECT_LT(r.velocity.norm(), 0.01 * n.sinking_axial) << file;
  }
}

}  // namespace
}  // namespace rotamag::plant
