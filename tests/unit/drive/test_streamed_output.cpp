// Streamed output (docs/drive.md "Streamed output"): the schedule playback (cubic Hermite within the horizon, the
// safe motions past it) against independent computations, and the coil drive's schedules: playback reproduces the
// drive's own samples, successive schedules join continuously (B and dB/dt) across setpoint changes, a stall shorter
// than the horizon changes nothing, a longer one is reported and the drive restarts from zero within the amplifier
// limits (V = R i + L di/dt, seed ch.2 Table 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "behaviour_config.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/recording_coil_port.h"
#include "rotamag/drive_core/schedule_playback.h"

namespace rotamag::drive {
namespace {

using testing::behaviourConfig;

// Seed ch.2 Table 1, per pair (independent of the coil model code).
constexpr double kTable1R[3] = {0.5, 0.9, 1.6};               // [Ohm]
constexpr double kTable1L[3] = {0.944e-3, 3.78e-3, 12.2e-3};  // [H]

// A cubic and its derivative: cubic Hermite interpolation reproduces it exactly (an independent check of the
// interpolation formula, not of its samples).
double cubic(double t, int i) { return 0.3 + i - 1.7 * t + (2.0 + i) * t * t - 4.0 * t * t * t; }
double cubicRate(double t, int i) { return -1.7 + 2 * (2.0 + i) * t - 12.0 * t * t; }

OutputSchedule cubicSchedule(double start, double period, int count, int outputs) {
  OutputSchedule s;
  s.start = start;
  s.period = period;
  s.count = count;
  for (int j = 0; j < count; ++j) {
    const double t = j * period;
    s.samples[j].count = outputs;
    for (int i = 0; i < outputs; ++i) {
      s.samples[j].value[i] = cubic(t, i);
      s.samples[j].rate[i] = cubicRate(t, i);
    }
  }
  return s;
}

TEST(SchedulePlayback, HermiteIsExactForCubicsAndAtTheSamples) {
  const OutputSchedule s = cubicSchedule(10.0, 1e-3, 121, 3);
  SafeOutputs safe;
  OutputFrame f;
  double worst = 0, worst_rate = 0;
  for (int k = 0; k <= 1200; ++k) {
    const double t = 10.0 + k * 0.0999e-3;  // off the sample grid, within the horizon
    ASSERT_EQ(playSchedule(s, safe, t, f), PlaybackPhase::kPlaying);
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(f.value[i] - cubic(t - 10.0, i)));
      worst_rate = std::max(worst_rate, std::abs(f.rate[i] - cubicRate(t - 10.0, i)));
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_rate, 1e-9);
  for (int j = 0; j < s.count; ++j) {
    playSchedule(s, safe, s.start + j * s.period, f);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f.value[i], s.samples[j].value[i], 1e-12) << "sample " << j;
  }
}

TEST(SchedulePlayback, PastTheEndEachOutputGoesToItsSafeMotion) {
  OutputSchedule s = cubicSchedule(0.0, 1e-3, 11, 4);
  SafeOutputs safe;
  safe.motion[0] = {SafeMotion::Kind::kRampToZero, 0.02, 0, 0};
  safe.motion[1] = {SafeMotion::Kind::kContinueRate, 0, 0, 0};
  safe.motion[2] = {SafeMotion::Kind::kApproach, 0, 5.0, 2.0};
  safe.motion[3] = {SafeMotion::Kind::kHold, 0, 0, 0};
  const OutputFrame last = s.samples[10];
  OutputFrame f;
  const double end = s.end();
  ASSERT_NEAR(end, 0.01, 1e-15);
  // 5 ms past the end: a quarter of the ramp, the rate continued, the approach under way, the hold.
  EXPECT_EQ(playSchedule(s, safe, end + 0.005, f), PlaybackPhase::kExpired);
  EXPECT_NEAR(f.value[0], 0.75 * last.value[0], 1e-12);
  EXPECT_NEAR(f.rate[0], -last.value[0] / 0.02, 1e-9);
  EXPECT_NEAR(f.value[1], last.value[1] + 0.005 * last.rate[1], 1e-12);
  EXPECT_NEAR(f.value[2], last.value[2] + 0.005 * 2.0, 1e-12);
  EXPECT_NEAR(f.rate[2], 2.0, 0);
  EXPECT_EQ(f.value[3], last.value[3]);
  EXPECT_EQ(f.rate[3], 0.0);
  // Ramp done at 20 ms: exactly zero; the approach arrives after |5 - v| / 2 s and holds the target.
  playSchedule(s, safe, end + 0.0201, f);
  EXPECT_EQ(f.value[0], 0.0);
  EXPECT_EQ(f.rate[0], 0.0);
  const double arrive = (5.0 - last.value[2]) / 2.0;
  playSchedule(s, safe, end + arrive + 1e-3, f);
  EXPECT_EQ(f.value[2], 5.0);
  EXPECT_EQ(f.rate[2], 0.0);
  // All safe once nothing moves (output 1 keeps its rate: set it to zero to be safe).
  s.samples[10].rate[1] = 0;
  EXPECT_EQ(playSchedule(s, safe, end + arrive + 1.0, f), PlaybackPhase::kSafe);
}

FieldSetpoint rotating(const Vec3& axis, double omega, double magnitude) {
  FieldSetpoint sp;
  sp.device_id = "helix0";
  sp.axis = axis.normalized();
  sp.angular_velocity = omega;
  sp.magnitude = magnitude;
  return sp;
}

// A coil drive on a streaming recording port (the schedules it writes are kept).
struct StreamRig {
  explicit StreamRig(DriveConfig cfg = behaviourConfig(), bool stream = true)
      : config(cfg), allocator(makeDriveAllocator(defaultCoilConfig(), cfg)), port(0), drive(init(cfg, stream)) {}
  DriveController init(const DriveConfig& cfg, bool stream) {
    if (stream) port.takeSchedules();
    return DriveController(cfg, allocator, port);
  }
  void tickAt(double time) {
    t = time;
    drive.tick(t);
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds * config.rate_hz));
    for (int k = 0; k < n; ++k) tickAt(t + 1.0 / config.rate_hz);
  }
  void send(const FieldSetpoint& sp) { drive.applySetpoint(sp, t); }
  DriveConfig config;
  FieldAllocator allocator;
  RecordingCoilPort port;
  DriveController drive;
  double t = 0;
};

// Ticks land on exact multiples of the period (integer tick counts), so the drive's steps equal the lookahead's.
double tickTime(long k) { return k * 1e-3; }

TEST(StreamedCoilDrive, PlaybackReproducesTheDrivesOwnSamples) {
  StreamRig r;
  ASSERT_TRUE(r.drive.core().streaming());
  long k = 0;
  r.tickAt(tickTime(k));
  r.send(rotating(Vec3(0.3, -0.5, 0.8), 60.0, 0.008));
  // Mid-slew (|B| and Omega still ramping): the schedule must follow the synthesiser's slews exactly.
  for (; k < 150; ++k) r.tickAt(tickTime(k + 1));
  const OutputSchedule s = r.port.lastSchedule();
  ASSERT_EQ(s.count, 121);
  EXPECT_DOUBLE_EQ(s.period, 1e-3);
  SafeOutputs safe = r.drive.core().config().safe_outputs;
  double worst = 0, scale = 0;
  OutputFrame f;
  for (int j = 1; j < s.count; ++j) {
    r.tickAt(tickTime(++k));  // keeps the heartbeat well within the watchdog (0.5 s)
    const Vec3 i = r.port.last().currents;
    playSchedule(s, safe, r.t, f);
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(f.value[c] - i[c]));
      scale = std::max(scale, std::abs(i[c]));
    }
  }
  std::printf("schedule vs the drive's own samples over 120 ms: worst %.3g A of %.3g A\n", worst, scale);
  EXPECT_GT(scale, 0.5);
  EXPECT_LT(worst, 1e-12 * std::max(1.0, scale) * 100);
}

// Successive schedules, each replacing the rest of the previous one at its start, played as the amplifiers do:
// the switch moves B and dB/dt by no more than the synthesiser's slew limits allow within one tick (the new target
// acts from the tick before), and by nothing (rounding) without a setpoint change.
TEST(StreamedCoilDrive, SuccessiveSchedulesJoinContinuously) {
  StreamRig r;
  const DriveConfig& c = r.config;
  const Mat3 K = r.allocator.fieldPerAmp();
  const SafeOutputs safe = r.drive.core().config().safe_outputs;
  long k = 0;
  r.tickAt(tickTime(k));
  r.send(rotating(Vec3(0, 0, 1), 40.0, 0.006));
  OutputSchedule prev;
  bool have_prev = false;
  double jump_b_quiet = 0, jump_db_quiet = 0, jump_b_change = 0, jump_db_change = 0;
  const FieldSetpoint changes[] = {rotating(Vec3(1, 0, 1), 40.0, 0.006), rotating(Vec3(1, 0, 1), -30.0, 0.008),
                                   rotating(Vec3(0, 1, 0.2), 80.0, 0.004), rotating(Vec3(0.2, 0.1, -1), 10.0, 0.009)};
  int next_change = 0;
  FieldSetpoint in_force = rotating(Vec3(0, 0, 1), 40.0, 0.006);
  for (; k < 2500; ++k) {
    const bool change = (k % 600 == 300) && next_change < 4;
    if (change) in_force = changes[next_change++];
    if (change || k % 20 == 0) r.send(in_force);  // the heartbeat: the same setpoint again changes nothing
    r.tickAt(tickTime(k + 1));
    const OutputSchedule& s = r.port.lastSchedule();
    if (have_prev) {
      OutputFrame old_f, new_f;
      playSchedule(prev, safe, s.start, old_f);
      playSchedule(s, safe, s.start, new_f);
      const Vec3 di(new_f.value[0] - old_f.value[0], new_f.value[1] - old_f.value[1], new_f.value[2] - old_f.value[2]);
      const Vec3 ddi(new_f.rate[0] - old_f.rate[0], new_f.rate[1] - old_f.rate[1], new_f.rate[2] - old_f.rate[2]);
      const double jb = (K * di).norm(), jdb = (K * ddi).norm();
      if (change) {
        jump_b_change = std::max(jump_b_change, jb);
        jump_db_change = std::max(jump_db_change, jdb);
      } else {
        jump_b_quiet = std::max(jump_b_quiet, jb);
        jump_db_quiet = std::max(jump_db_quiet, jdb);
      }
    }
    prev = s;
    have_prev = true;
  }
  ASSERT_EQ(next_change, 4);
  // One tick T of a different target: |dB| <= T (|B|' + |B| (axis rate + phase rate + Omega' T)) and
  // |d(dB/dt)| <= |B|' + |B| (axis rate + phase rate + 2 Omega' T) + |B|' T |Omega| (|B| <= max_field).
  const double T = 1.0 / c.rate_hz, B = c.max_field, W = c.max_omega;
  const double bound_b = T * (c.max_magnitude_rate + B * (c.max_axis_rate + c.max_phase_rate + c.max_omega_accel * T));
  const double bound_db = c.max_magnitude_rate + B * (c.max_axis_rate + c.max_phase_rate + 2 * c.max_omega_accel * T) +
                          c.max_magnitude_rate * T * W;
  std::printf("schedule switches: quiet |dB| %.3g T, |d(dB/dt)| %.3g T/s; at a setpoint change |dB| %.3g T (bound "
              "%.3g), |d(dB/dt)| %.3g T/s (bound %.3g); per tick B moves up to %.3g T\n",
              jump_b_quiet, jump_db_quiet, jump_b_change, bound_b, jump_db_change, bound_db, B * W * T);
  EXPECT_LT(jump_b_quiet, 1e-15);
  EXPECT_LT(jump_db_quiet, 1e-12);
  EXPECT_LT(jump_b_change, bound_b);
  EXPECT_LT(jump_db_change, bound_db);
  EXPECT_GT(jump_b_change, 0.0) << "the changes did not reach the schedules";
}

// A stall shorter than the horizon: the drive's first output after it is exactly what the port played from the
// schedule meanwhile (no phase lag, no step); with plain frames the drive would have stepped 50 ms for 80.
TEST(StreamedCoilDrive, StallWithinTheHorizonChangesNothing) {
  StreamRig r;
  long k = 0;
  r.tickAt(tickTime(k));
  r.send(rotating(Vec3(0, 1, 1), 50.0, 0.008));
  for (; k < 800; ++k) {
    if (k % 20 == 0) r.send(rotating(Vec3(0, 1, 1), 50.0, 0.008));
    r.tickAt(tickTime(k + 1));
  }
  const OutputSchedule s = r.port.lastSchedule();
  const SafeOutputs safe = r.drive.core().config().safe_outputs;
  k += 80;  // 80 ms without a tick
  r.tickAt(tickTime(k));
  OutputFrame played;
  EXPECT_EQ(playSchedule(s, safe, r.t, played), PlaybackPhase::kPlaying);
  const Vec3 i = r.port.last().currents;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(i[c], played.value[c], 1e-9) << "channel " << c;
  EXPECT_EQ(r.drive.core().status().stream_expirations, 0u);
}

// A stall beyond the horizon: reported, the drive restarts from what the amplifiers do (0 A after their ramp),
// rises within the amplifiers' voltage (R i + L di/dt <= supply, Table 1) and reaches the setpoint's currents again.
TEST(StreamedCoilDrive, StallBeyondTheHorizonRestartsFromZeroAndIsReported) {
  StreamRig r;
  long k = 0;
  r.tickAt(tickTime(k));
  const FieldSetpoint sp = rotating(Vec3(1, 0, 0), 60.0, 0.008);
  r.send(sp);
  double amplitude_before = 0;
  for (; k < 1500; ++k) {
    if (k % 20 == 0) r.send(sp);
    r.tickAt(tickTime(k + 1));
    if (k > 1000) amplitude_before = std::max(amplitude_before, r.port.last().currents.norm());
  }
  k += 2000;  // 2 s stopped; the planner's setpoints queued meanwhile arrive before the first tick
  r.t = tickTime(k);
  r.send(sp);
  std::vector<DriveEvent> events;
  r.drive.takeEvents(events);
  r.tickAt(tickTime(k));
  r.drive.takeEvents(events);
  bool reported = false;
  for (const DriveEvent& e : events) reported |= e.kind == DriveEvent::Kind::kStreamExpired && e.error;
  EXPECT_TRUE(reported);
  EXPECT_EQ(r.drive.core().status().stream_expirations, 1u);
  EXPECT_EQ(r.drive.mode(), DriveMode::kRunning);
  EXPECT_EQ(r.port.last().currents.norm(), 0.0) << "the restart must start where the amplifiers are: 0 A";
  // Back up, within the voltage the allocation budgets (margin 0.98 of the supply).
  const CoilConfig coils = defaultCoilConfig();
  double worst_v = 0, amplitude_after = 0;
  for (int n = 0; n < 1500; ++n, ++k) {
    if (k % 20 == 0) r.send(sp);
    r.tickAt(tickTime(k + 1));
    const auto& last = r.port.last();
    for (int c = 0; c < 3; ++c)
      worst_v = std::max(worst_v, std::abs(kTable1R[c] * last.currents[c] + kTable1L[c] * last.rates[c]) /
                                      coils.amplifiers[c].supply_voltage);
    if (n > 1000) amplitude_after = std::max(amplitude_after, last.currents.norm());
  }
  std::printf("after a 2 s stall: peak |V|/V_supply %.3f while rising; amplitude %.4f A (before %.4f A)\n", worst_v,
              amplitude_after, amplitude_before);
  EXPECT_LT(worst_v, 1.0);
  EXPECT_NEAR(amplitude_after, amplitude_before, 1e-3 * amplitude_before);
  EXPECT_EQ(r.drive.core().status().stream_expirations, 1u);
}

// A port that does not take schedules gets plain frames, and the configuration can turn streaming off.
TEST(StreamedCoilDrive, PlainPortsAndAZeroHorizonDoNotStream) {
  StreamRig plain(DriveConfig{}, false);
  EXPECT_FALSE(plain.drive.core().streaming());
  DriveConfig off;
  off.stream_horizon = 0;
  StreamRig r(off, true);
  EXPECT_FALSE(r.drive.core().streaming());
  r.tickAt(0.001);
  EXPECT_EQ(r.port.schedules(), 0u);
}

}  // namespace
}  // namespace rotamag::drive
