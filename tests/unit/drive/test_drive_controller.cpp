// DriveController: setpoint rejection, watchdog, disable, shutdown, faults, and the limits that protect the
// amplifiers: |i| <= max_current and V = R i + L di/dt <= max_voltage per pair with the seed's Table 1 R, L
// (seed ch.2 sec.4.1), for random and adversarial setpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "behaviour_config.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/recording_coil_port.h"

namespace rotamag::drive {
namespace {

using testing::behaviourConfig;

// Seed ch.2 Table 1, per pair: inner (x), middle (y), outer (z). Independent of the coil model code.
constexpr double kTable1R[3] = {0.5, 0.9, 1.6};            // [Ohm]
constexpr double kTable1L[3] = {0.944e-3, 3.78e-3, 12.2e-3};  // [H]
constexpr double kS16A8Continuous = 8.0;                  // [A] (seed ch.2 sec.4.1)

CoilConfig coilsWithSupply(double supply_voltage) {
  CoilConfig c = defaultCoilConfig();
  for (auto& a : c.amplifiers) a.supply_voltage = supply_voltage;
  return c;
}

struct Rig {
  explicit Rig(const CoilConfig& coils = defaultCoilConfig(), DriveConfig cfg = behaviourConfig())
      : config(cfg), allocator(makeDriveAllocator(coils, cfg)), port(200000), drive(cfg, allocator, port) {}
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds * config.rate_hz));
    for (int k = 0; k < n; ++k) tickOnce();
  }
  void tickOnce() {
    t += 1.0 / config.rate_hz;
    drive.tick(t);
  }
  SetpointResult send(const FieldSetpoint& sp) { return drive.applySetpoint(sp, t); }
  DriveConfig config;
  FieldAllocator allocator;
  RecordingCoilPort port;
  DriveController drive;
  double t = 0;
};

FieldSetpoint rotating(const Vec3& axis, double omega, double magnitude) {
  FieldSetpoint sp;
  sp.device_id = "helix0";
  sp.axis = axis.normalized();
  sp.angular_velocity = omega;
  sp.magnitude = magnitude;
  return sp;
}

TEST(SetpointValidation, NamesTheReason) {
  const SetpointLimits lim{2 * kPi * 30, 0.012};
  FieldSetpoint ok = rotating(Vec3(1, 2, 3), 50, 0.005);
  EXPECT_EQ(validateSetpoint(ok, lim), "");
  auto reason = [&](auto mutate) {
    FieldSetpoint sp = ok;
    mutate(sp);
    return validateSetpoint(sp, lim);
  };
  EXPECT_NE(reason([](FieldSetpoint& s) { s.axis = Vec3(NAN, 0, 1); }).find("axis not finite"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.axis = Vec3::Zero(); }).find("unit"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.axis = Vec3(0, 0, 1.002); }).find("unit"), std::string::npos);
  EXPECT_EQ(reason([](FieldSetpoint& s) { s.axis = Vec3(0, 0, 1.0009); }), "");
  EXPECT_EQ(reason([](FieldSetpoint& s) { s.angular_velocity = -50; }), "");  // signed: the spin sense
  EXPECT_NE(reason([](FieldSetpoint& s) { s.angular_velocity = 1e6; }).find("max_omega"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.angular_velocity = -1e6; }).find("max_omega"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.angular_velocity = INFINITY; }).find("not finite"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.magnitude = NAN; }).find("magnitude not finite"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.magnitude = -1e-3; }).find("negative"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.magnitude = 5.0; }).find("max_field"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.device_id = std::string(33, 'd'); }).find("device_id"), std::string::npos);
  EXPECT_EQ(reason([](FieldSetpoint& s) { s.device_id = std::string(32, 'd'); }), "");
  EXPECT_NE(reason([](FieldSetpoint& s) { s.phase_reference = s.axis * 1e300; }).find("parallel"), std::string::npos);
  EXPECT_NE(reason([](FieldSetpoint& s) { s.phase_reference = Vec3(INFINITY, 0, 0); }).find("phase_reference"),
            std::string::npos);
}

// Bad setpoints are rejected with a reason, counted, and leave the target as it was: the output is
// bit-identical to a drive that never saw them.
TEST(DriveController, BadSetpointsRejectedOutputUnchanged) {
  Rig rig, reference;
  const FieldSetpoint good = rotating(Vec3(0.3, -0.4, 1), 2 * kPi * 10, 0.006);
  ASSERT_TRUE(rig.send(good).applied);
  ASSERT_TRUE(reference.send(good).applied);
  rig.run(0.1);
  reference.run(0.1);
  std::vector<FieldSetpoint> bad;
  auto with = [&](auto mutate) {
    FieldSetpoint sp = good;
    mutate(sp);
    bad.push_back(sp);
  };
  with([](FieldSetpoint& s) { s.axis = Vec3(NAN, 0, 1); });
  with([](FieldSetpoint& s) { s.axis = Vec3::Zero(); });
  with([](FieldSetpoint& s) { s.angular_velocity = -1e9; });  // signed, but |Omega| above max_omega
  with([](FieldSetpoint& s) { s.angular_velocity = 1e9; });
  with([](FieldSetpoint& s) { s.magnitude = NAN; });
  with([](FieldSetpoint& s) { s.magnitude = -0.001; });
  with([](FieldSetpoint& s) { s.magnitude = 100.0; });
  with([](FieldSetpoint& s) { s.phase_reference = Vec3(NAN, 1, 0); });
  for (const FieldSetpoint& sp : bad) {
    const Vec3 before = rig.port.last().currents;
    const SetpointResult r = rig.send(sp);
    EXPECT_FALSE(r.accepted);
    EXPECT_FALSE(r.reason.empty());
    EXPECT_EQ(rig.port.last().currents, before);  // nothing written by a rejection
    for (int k = 0; k < 40; ++k) {
      rig.tickOnce();
      reference.tickOnce();
      ASSERT_EQ(rig.port.last().currents, reference.port.last().currents);
      ASSERT_EQ(rig.port.last().rates, reference.port.last().rates);
    }
  }
  EXPECT_EQ(rig.drive.status().rejected_setpoints, bad.size());
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_NE(rig.drive.status().last_error.find("rejected setpoint"), std::string::npos);
  std::vector<DriveEvent> events;
  rig.drive.takeEvents(events);
  int rejected = 0;
  for (const auto& e : events) rejected += e.kind == DriveEvent::Kind::kRejected;
  EXPECT_EQ(rejected, static_cast<int>(bad.size()));
  EXPECT_GT(rig.port.last().currents.norm(), 0.1);
  // Rejected setpoints are no heartbeat: the watchdog still trips on time (last valid setpoint at t = 0).
  for (int k = 0; k < 100; ++k) rig.send(bad[k % bad.size()]), rig.tickOnce();
  EXPECT_EQ(rig.drive.mode(), DriveMode::kWatchdog);
}

// Watchdog: no valid setpoint for watchdog_timeout -> every channel ramps to zero within timeout + |B|/rate,
// holds exact zeros, and the next valid setpoint resumes.
TEST(DriveController, WatchdogRampsToZeroAndResumes) {
  Rig rig;
  const double b = 0.01;
  rig.send(rotating(Vec3(1, 1, 1), 2 * kPi * 5, b));
  rig.run(0.45);
  const double t0 = 0;
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_GT(rig.port.last().currents.norm(), 1.0);
  const double deadline = t0 + rig.config.watchdog_timeout + b / rig.config.ramp_down_rate + 2.0 / rig.config.rate_hz;
  bool tripped = false;
  while (rig.t < deadline) {
    rig.tickOnce();
    if (rig.drive.mode() == DriveMode::kWatchdog && !tripped) {
      tripped = true;
      EXPECT_GT(rig.t, rig.config.watchdog_timeout);
      EXPECT_LT(rig.t, rig.config.watchdog_timeout + 1.5 / rig.config.rate_hz);
    }
  }
  EXPECT_TRUE(tripped);
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());
  EXPECT_TRUE(rig.drive.synthesizer().isZero());
  for (int k = 0; k < 1000; ++k) {
    rig.tickOnce();
    ASSERT_EQ(rig.port.last().currents, Vec3::Zero());
    ASSERT_EQ(rig.port.last().rates, Vec3::Zero());
  }
  EXPECT_EQ(rig.drive.mode(), DriveMode::kWatchdog);
  EXPECT_EQ(rig.drive.status().watchdog_trips, 1u);
  ASSERT_TRUE(rig.send(rotating(Vec3::UnitZ(), 2 * kPi * 5, b)).applied);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  rig.run(0.1);
  EXPECT_GT(rig.port.last().currents.norm(), 0.1);
}

// A heartbeat of valid setpoints keeps the drive running indefinitely.
TEST(DriveController, HeartbeatKeepsRunning) {
  Rig rig;
  for (int k = 0; k < 40; ++k) {
    rig.send(rotating(Vec3::UnitY(), 20.0, 0.004));
    rig.run(0.1);
  }
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_EQ(rig.drive.status().watchdog_trips, 0u);
}

// Issue 12: with the shipped defaults (watchdog 4 setpoint periods, 0.6 T/s ramp) a 50 Hz setpoint stream keeps
// the drive running, and once it stops every channel is at 0 A within 100 ms of the last setpoint.
TEST(DriveController, ShippedTimingSafeWithin100ms) {
  Rig rig(defaultCoilConfig(), DriveConfig{});
  double last_setpoint = 0;
  for (int k = 0; k < 100; ++k) {  // 2 s at 50 Hz: the soft start reaches 8 mT (0.02 T/s)
    rig.send(rotating(Vec3(0, 1, 1), 30.0, 0.008));
    last_setpoint = rig.t;
    rig.run(0.02);
  }
  ASSERT_EQ(rig.drive.mode(), DriveMode::kRunning);
  ASSERT_EQ(rig.drive.status().watchdog_trips, 0u);
  ASSERT_GT(rig.port.last().currents.cwiseAbs().maxCoeff(), 1.0);
  double safe_at = -1;
  for (int k = 0; k < 1000 && safe_at < 0; ++k) {
    rig.tickOnce();
    if (rig.port.last().currents.cwiseAbs().maxCoeff() < 1e-9) safe_at = rig.t - last_setpoint;
  }
  ASSERT_GT(safe_at, 0) << "never at 0 A";
  EXPECT_GT(safe_at, rig.config.watchdog_timeout);  // the watchdog, not something earlier, acted
  EXPECT_LE(safe_at, 0.100);
  EXPECT_EQ(rig.drive.status().watchdog_trips, 1u);
}

// DriveControl disable: ramp to zero, then exact zeros with the output disabled every tick (zero()); setpoints
// are not applied until re-armed, and re-arming waits for a fresh setpoint.
TEST(DriveController, DisableWritesExactZeros) {
  Rig rig;
  rig.send(rotating(Vec3(0, 1, 1), 30.0, 0.008));
  rig.run(0.5);
  ASSERT_GT(rig.port.last().currents.norm(), 1.0);
  rig.drive.applyControl(false, "operator stop", rig.t);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kDisabled);
  rig.run(0.008 / rig.config.ramp_down_rate + 0.01);
  const uint64_t zeros = rig.port.zeros();
  EXPECT_GT(zeros, 0u);
  for (int k = 0; k < 200; ++k) {
    rig.tickOnce();
    ASSERT_TRUE(rig.port.last().zero_call);
    ASSERT_FALSE(rig.port.last().enabled);
    ASSERT_EQ(rig.port.last().currents, Vec3::Zero());
  }
  EXPECT_EQ(rig.port.zeros(), zeros + 200);
  const SetpointResult ignored = rig.send(rotating(Vec3::UnitX(), 10.0, 0.005));
  EXPECT_TRUE(ignored.accepted);
  EXPECT_FALSE(ignored.applied);
  rig.run(0.2);
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());
  rig.drive.applyControl(true, "operator go", rig.t);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  rig.run(0.2);
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());  // no stale setpoint resumed
  EXPECT_TRUE(rig.send(rotating(Vec3::UnitX(), 10.0, 0.005)).applied);
  rig.run(0.3);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_GT(rig.port.last().currents.norm(), 0.5);
}

// setpoint.enable = false: idle, ramp to zero, then exact zeros (amplifier stays enabled, ready).
TEST(DriveController, SetpointEnableFalseRampsToIdleZero) {
  Rig rig;
  rig.send(rotating(Vec3(1, 0, 1), 30.0, 0.008));
  rig.run(0.5);
  FieldSetpoint off = rotating(Vec3(1, 0, 1), 30.0, 0.008);
  off.enable = false;
  ASSERT_TRUE(rig.send(off).applied);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  for (int k = 0; k < 400; ++k) {
    rig.send(off);  // keeps the heartbeat
    rig.tickOnce();
  }
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());
  EXPECT_EQ(rig.port.last().rates, Vec3::Zero());
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
}

// Limits under random and adversarial setpoints: every command within the continuous current rating and the
// pair voltage V = R i + L di/dt (Table 1 R, L) within supply - headroom; the hard clamp never acts. Run with
// the seed's 48 V supply and with a 16 V supply where the voltage limit binds above ~58 rad/s on the z pair.
void checkLimits(double supply_voltage, unsigned seed) {
  SCOPED_TRACE("supply " + std::to_string(supply_voltage) + " V");
  Rig rig(coilsWithSupply(supply_voltage));
  const double v_max = supply_voltage - AmplifierLimits{}.voltage_headroom;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double max_omega = rig.config.max_omega, max_field = rig.config.max_field;
  Vec3 last_axis = Vec3::UnitZ();
  double worst_i = 0, worst_v = 0;
  bool saw_limited = false;
  for (int k = 0; k < 30000; ++k) {
    FieldSetpoint sp;
    const double r = uni(rng);
    if (k % 50 == 0 || r < 0.02) {
      // A random axis in the hemisphere of the present one (as a planner keeps it) and a random Omega >= 0.
      Vec3 axis(gauss(rng), gauss(rng), gauss(rng));
      if (axis.dot(rig.drive.synthesizer().axis()) < 0) axis = -axis;
      sp = rotating(axis, max_omega * uni(rng), max_field * uni(rng));
      if (uni(rng) < 0.3) sp.phase_reference = Vec3(gauss(rng), gauss(rng), gauss(rng));
    } else if (r < 0.05) {
      // Adversarial: everything at the validation limits, new phase reference every tick, and the axis either
      // flipped (a spin reversal through zero: the plane is kept) or turned by 89 degrees (the largest turn the
      // synthesiser makes, at max_axis_rate, on top of Omega).
      // The same field written the other way round, (-axis, -Omega), must also be taken as what it is.
      const double a = uni(rng);
      const Vec3 axis = rig.drive.synthesizer().targetAxis();
      const double sense = rig.drive.synthesizer().targetOmega() < 0 ? -1.0 : 1.0;
      if (a < 0.4) {
        sp = rotating(-axis, -sense * max_omega, max_field);                     // the same spin sense
      } else if (a < 0.6) {
        sp = rotating(-axis, sense * max_omega, max_field);                      // spin reversal
      } else {
        const Vec3 n = axis.unitOrthogonal();
        sp = rotating(Eigen::AngleAxisd(89.0 * kPi / 180, n) * axis, sense * max_omega, max_field);
      }
      sp.phase_reference = Vec3(gauss(rng), gauss(rng), gauss(rng));
    } else if (r < 0.06) {
      // Adversarial: the worst axes for each channel (field plane containing the weakest pair).
      const Vec3 axes[] = {Vec3::UnitX(), Vec3::UnitY(), Vec3(1, 1, 0), Vec3(1, 0, 1), Vec3(0, 1, 1)};
      sp = rotating(axes[static_cast<int>(uni(rng) * 5) % 5], max_omega, max_field);
    } else if (r < 0.07) {
      sp = rotating(last_axis, 0.0, max_field);  // static field at full magnitude
    } else if (r < 0.075) {
      sp = rotating(last_axis, max_omega, max_field);
      sp.enable = false;
    } else {
      rig.tickOnce();
      continue;
    }
    last_axis = sp.axis;
    rig.send(sp);
    saw_limited = saw_limited || rig.drive.status().limit_scale < 1;
    rig.tickOnce();
  }
  for (const auto& s : rig.port.history()) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_LE(std::abs(s.currents[c]), kS16A8Continuous);
      const double v = kTable1R[c] * s.currents[c] + kTable1L[c] * s.rates[c];
      ASSERT_LE(std::abs(v), v_max);
      worst_i = std::max(worst_i, std::abs(s.currents[c]) / kS16A8Continuous);
      worst_v = std::max(worst_v, std::abs(v) / v_max);
    }
  }
  EXPECT_EQ(rig.port.dropped(), 0u);
  EXPECT_EQ(rig.drive.status().hard_clamps, 0u);
  EXPECT_TRUE(saw_limited);
  // The limits were approached, so the checks above were not vacuous.
  EXPECT_GT(std::max(worst_i, worst_v), 0.9);
  if (supply_voltage < 20) {
    EXPECT_GT(worst_v, 0.9);
  }
  std::printf("supply %.0f V: worst |i|/i_max %.4f, worst |V|/V_max %.4f, feasibility caps %llu\n", supply_voltage,
              worst_i, worst_v, static_cast<unsigned long long>(rig.drive.status().feasibility_caps));
  ::testing::Test::RecordProperty("worst_current_fraction_" + std::to_string(static_cast<int>(supply_voltage)), std::to_string(worst_i));
  ::testing::Test::RecordProperty("worst_voltage_fraction_" + std::to_string(static_cast<int>(supply_voltage)), std::to_string(worst_v));
}

TEST(DriveController, RandomAndAdversarialSetpointsStayWithinLimitsSeedSupply) { checkLimits(48.0, 7); }
TEST(DriveController, RandomAndAdversarialSetpointsStayWithinLimitsLowSupply) { checkLimits(16.0, 11); }

// An infeasible setpoint is scaled down as a whole: the synthesised field keeps the requested axis (B = K i
// lies in the plane normal to it), the magnitude equals the allocator's bound, and the change is reported once.
TEST(DriveController, InfeasibleSetpointKeepsAxis) {
  Rig rig(coilsWithSupply(16.0));
  const Vec3 axis = Vec3(1, 0.2, 0.1).normalized();   // field plane close to y-z: the outer pair carries it
  const double omega = rig.config.max_omega;
  for (int k = 0; k < 10; ++k) rig.send(rotating(axis, omega, rig.config.max_field));
  const double bound = rig.allocator.maxRotatingMagnitude(axis, omega);
  ASSERT_LT(bound, rig.config.max_field);
  EXPECT_NEAR(rig.drive.status().limit_scale, bound / rig.config.max_field, 1e-12);
  EXPECT_EQ(rig.drive.status().limiting.rfind("voltage", 0), 0u) << rig.drive.status().limiting;
  std::vector<DriveEvent> events;
  rig.drive.takeEvents(events);
  int limit_events = 0;
  for (const auto& e : events) limit_events += e.kind == DriveEvent::Kind::kLimitChanged;
  EXPECT_EQ(limit_events, 1);
  for (int k = 0; k < 1000; ++k) {
    if (k % 100 == 0) rig.send(rotating(axis, omega, rig.config.max_field));
    rig.tickOnce();
  }
  EXPECT_NEAR(rig.drive.synthesizer().magnitude(), bound, 1e-12);
  EXPECT_NEAR((rig.drive.synthesizer().axis() - axis).norm(), 0.0, 1e-15);
  EXPECT_TRUE(rig.drive.synthesizer().axisSettled());
  for (int k = 0; k < 200; ++k) {
    rig.tickOnce();
    const Vec3 b = rig.allocator.fieldPerAmp() * rig.port.last().currents;
    ASSERT_NEAR(b.dot(axis), 0.0, 1e-12);
    ASSERT_NEAR(b.norm(), bound, 1e-9);
  }
  // Feasible again: reported once more.
  rig.send(rotating(axis, omega, 0.1 * bound));
  rig.send(rotating(axis, omega, 0.1 * bound));
  rig.drive.takeEvents(events);
  limit_events = 0;
  for (const auto& e : events) limit_events += e.kind == DriveEvent::Kind::kLimitChanged;
  EXPECT_EQ(limit_events, 1);
  EXPECT_EQ(rig.drive.status().limit_scale, 1.0);
}

// Shutdown from full field reaches exact zeros within shutdown_ramp_time (0.2 s) plus one tick.
TEST(DriveController, ShutdownRampsWithinBudget) {
  Rig rig;
  for (int k = 0; k < 8; ++k) {
    rig.send(rotating(Vec3::UnitZ(), 2 * kPi * 20, 0.01));
    rig.run(0.1);
  }
  ASSERT_NEAR(rig.drive.synthesizer().magnitude(), 0.01, 1e-12);
  rig.drive.requestShutdown();
  const double t0 = rig.t;
  while (!rig.drive.shutdownComplete() && rig.t < t0 + 1.0) rig.tickOnce();
  EXPECT_TRUE(rig.drive.shutdownComplete());
  EXPECT_LE(rig.t - t0, rig.config.shutdown_ramp_time + 1.5 / rig.config.rate_hz);
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_FALSE(rig.send(rotating(Vec3::UnitZ(), 10, 0.01)).applied);
}

// A failing port faults the drive: zeros, latched until DriveControl enable; never a stale field afterwards.
TEST(DriveController, PortErrorFaultsAndRearms) {
  Rig rig;
  rig.send(rotating(Vec3::UnitX(), 10.0, 0.005));
  rig.run(0.3);
  rig.port.failNext(1);
  rig.tickOnce();
  EXPECT_EQ(rig.drive.mode(), DriveMode::kFault);
  EXPECT_EQ(rig.drive.status().port_errors, 1u);
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_FALSE(rig.send(rotating(Vec3::UnitX(), 10.0, 0.005)).applied);
  rig.run(0.1);
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());
  rig.drive.applyControl(true, "re-arm", rig.t);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kIdle);
  rig.run(0.1);
  EXPECT_EQ(rig.port.last().currents, Vec3::Zero());
  rig.send(rotating(Vec3::UnitX(), 10.0, 0.005));
  rig.run(0.3);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kRunning);
  EXPECT_GT(rig.port.last().currents.norm(), 0.5);
}

// start_enabled = false: disabled from the first tick, exact zeros, setpoints ignored until enabled.
TEST(DriveController, StartDisabled) {
  DriveConfig cfg;
  cfg.start_enabled = false;
  Rig rig(defaultCoilConfig(), cfg);
  EXPECT_EQ(rig.drive.mode(), DriveMode::kDisabled);
  EXPECT_FALSE(rig.send(rotating(Vec3::UnitX(), 10.0, 0.005)).applied);
  rig.run(0.2);
  EXPECT_TRUE(rig.port.last().zero_call);
  EXPECT_EQ(rig.port.writes(), 0u);
}

// Currents are K^-1 B: the field made by the commanded currents is the synthesised field.
TEST(DriveController, CurrentsReproduceTheSynthesisedField) {
  Rig rig;
  rig.send(rotating(Vec3(0.2, 0.5, -1), 40.0, 0.007));
  for (int k = 0; k < 700; ++k) {
    rig.tickOnce();
    const Vec3 b = rig.allocator.fieldPerAmp() * rig.port.last().currents;
    ASSERT_NEAR((b - rig.drive.synthesizer().field()).norm(), 0.0, 1e-15);
    const Vec3 db = rig.allocator.fieldPerAmp() * rig.port.last().rates;
    ASSERT_NEAR((db - rig.drive.synthesizer().fieldRate()).norm(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace rotamag::drive
