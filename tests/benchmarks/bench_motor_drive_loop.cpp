// Actuator-motor drive loop benchmark (the motor drive's counterpart of bench_drive_loop).
//  1. Self-timed: the real MotorDrive (drive core + motor allocator) ticking at rate_hz (1 kHz) under PeriodicLoop
//     (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC) into a RecordingMotorPort for ~5 s, setpoints at 100 Hz:
//     the magnet circling the device workspace (radius 50 mm, 0.1 rad/s) with a turning rotation axis, spinning
//     at 5 Hz; for the last tenth of every second the ch.5 law (mean 7.5 rad/s) instead. Period error p50/p99/max, wake latency, overruns, tick
//     compute time.
//  2. Google Benchmark: one tick (constant spin, ch.5 law, pose moving), setpoint application, and one tick on
//     the canopen port (CiA 402 master: receive, supervise, RPDO1 + SYNC) against the unit tests' scripted drive
//     (whose own cost, answering SYNC with two TPDOs, is included).
// Options: --loop-seconds=S (default 5, 0 skips part 1), --realtime (try SCHED_FIFO), plus Google Benchmark's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../unit/motor_drive/cia402_fake_drive.h"  // the scripted CiA 402 drive of the unit tests
#include "rotamag/drive_core/loop_timing.h"
#include "rotamag/motor_drive/canopen_motor_port.h"
#include "rotamag/motor_drive/robot_arm.h"
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/recording_motor_port.h"

namespace {

using namespace rotamag::motor;
using rotamag::kPi;
using rotamag::Vec3;
using rotamag::drive::DurationStats;
using rotamag::drive::PeriodicLoop;
using rotamag::drive::modeName;
using rotamag::drive::monotonicNs;
using rotamag::drive::tryRealtime;

MagnetSetpoint setpointAt(double t, uint8_t law = 0) {
  MagnetSetpoint sp;
  sp.device_id = "capsule";
  sp.position = Vec3(0.05 * std::cos(0.1 * t), 0.05 * std::sin(0.1 * t), 0.15);
  sp.rotation_axis = Vec3(std::cos(0.2 * t), std::sin(0.2 * t), 0.0);
  // 5 Hz constant; the ch.5 law at a mean 7.5 rad/s (K_hat = 2.9, near the seed's 3: its peak acceleration
  // 41.64 K_hat^2 = 350 rad/s^2 stays inside max_spin_acceleration).
  sp.angular_velocity = law ? 7.5 : 2 * kPi * 5;
  sp.speed_law = law;
  sp.enable = true;
  return sp;
}

void runLoop(double seconds, bool realtime) {
  const MotorDriveConfig cfg;
  RecordingMotorPort port(cfg.retract_position);
  MotorDrive drive(cfg, port);
  if (realtime) {
    std::string why;
    const bool ok = tryRealtime(80, why);
    std::printf("realtime: %s%s\n", ok ? "SCHED_FIFO" : "not permitted", why.empty() ? "" : (" (" + why + ")").c_str());
  }
  PeriodicLoop loop(cfg.rate_hz);
  DurationStats compute;
  std::vector<DriveEvent> events;
  events.reserve(256);
  const int setpoint_every = static_cast<int>(cfg.rate_hz / 100);
  const int n = static_cast<int>(seconds * cfg.rate_hz);
  double t0 = 0;
  for (int k = 0; k < n; ++k) {
    const double now = loop.waitNext();
    if (k == 0) t0 = now;
    const int64_t c0 = monotonicNs();
    if (k % setpoint_every == 0) {
      const double t = now - t0;
      drive.applySetpoint(setpointAt(t, std::fmod(t, 1.0) > 0.9 ? 1 : 0), now);
    }
    drive.tick(now);
    drive.takeEvents(events);
    compute.record((monotonicNs() - c0) * 1e-9);
  }
  const double elapsed = loop.ticks() > 0 ? (monotonicNs() * 1e-9 - t0) : 0;
  std::printf("motor drive loop %.1f s: %llu ticks (%.1f Hz achieved), mode %s, %llu port writes, hard clamps %llu, "
              "setpoints %llu accepted / %llu rejected\n",
              seconds, static_cast<unsigned long long>(loop.ticks()), loop.ticks() / std::max(elapsed, 1e-9),
              modeName(drive.mode()), static_cast<unsigned long long>(port.writes()),
              static_cast<unsigned long long>(drive.status().hard_clamps),
              static_cast<unsigned long long>(drive.status().accepted_setpoints),
              static_cast<unsigned long long>(drive.status().rejected_setpoints));
  std::printf("  period error  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", loop.periodError().quantile(0.5) * 1e6,
              loop.periodError().quantile(0.99) * 1e6, loop.periodError().max() * 1e6);
  std::printf("  wake latency  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", loop.wakeLatency().quantile(0.5) * 1e6,
              loop.wakeLatency().quantile(0.99) * 1e6, loop.wakeLatency().max() * 1e6);
  std::printf("  tick compute  p50 %8.1f us  p99 %8.1f us  max %8.1f us (1 us bins)\n", compute.quantile(0.5) * 1e6,
              compute.quantile(0.99) * 1e6, compute.max() * 1e6);
  std::printf("  overruns %llu\n", static_cast<unsigned long long>(loop.overruns()));
}

struct Rig {
  Rig() : port(cfg.retract_position), drive(cfg, port) {}
  MotorDriveConfig cfg;
  RecordingMotorPort port;
  MotorDrive drive;
  double t = 0;
  void tick() {
    t += 1e-3;
    drive.tick(t);
  }
};

void tickBench(benchmark::State& state, uint8_t law, bool moving) {
  Rig rig;
  for (int k = 0; k < 5000; ++k) {  // spun up and at the work point
    if (k % 10 == 0) rig.drive.applySetpoint(setpointAt(moving ? rig.t : 0, law), rig.t);
    rig.tick();
  }
  int k = 0;
  for (auto _ : state) {
    if (++k % 10 == 0) rig.drive.applySetpoint(setpointAt(moving ? rig.t : 0, law), rig.t);  // 100 Hz heartbeat
    rig.tick();
    benchmark::DoNotOptimize(rig.port.last().cmd);
  }
  if (rig.drive.mode() != DriveMode::kRunning) state.SkipWithError("the drive is not running");
}

void BM_MotorTickConstantSpin(benchmark::State& state) { tickBench(state, 0, false); }
BENCHMARK(BM_MotorTickConstantSpin);

void BM_MotorTickLateralLaw(benchmark::State& state) { tickBench(state, 1, false); }
BENCHMARK(BM_MotorTickLateralLaw);

void BM_MotorTickPoseMoving(benchmark::State& state) { tickBench(state, 0, true); }
BENCHMARK(BM_MotorTickPoseMoving);

void BM_MotorTickCanopenPort(benchmark::State& state) {
  MotorDriveConfig cfg;
  cfg.port = "canopen";
  test::ManualClock clock;
  test::FakeCia402Drive bus(cfg.canopen.node_id, clock);
  FixedMount arm;
  CanopenMotorPort port(cfg.canopen, bus, arm, cfg.retract_position, [&clock] { return clock.t; });
  MotorDrive drive(cfg, port);
  const MagnetSetpoint sp = setpointAt(0);
  int k = 0;
  auto tick = [&] {
    if (++k % 10 == 0) drive.applySetpoint(sp, clock.t);
    clock.t += 1e-3;
    drive.tick(clock.t);
    if (k % 4096 == 0) bus.clearLogs();  // the fake records every frame
  };
  for (int i = 0; i < 5000; ++i) tick();  // enabled and spun up
  for (auto _ : state) tick();
  if (drive.mode() != DriveMode::kRunning || port.axis().state() != Cia402Axis::AxisState::kEnabled)
    state.SkipWithError("the canopen axis is not running");
}
BENCHMARK(BM_MotorTickCanopenPort);

void BM_MotorApplySetpoint(benchmark::State& state) {
  Rig rig;
  const MagnetSetpoint sp = setpointAt(0.3);
  for (auto _ : state) {
    SetpointResult r = rig.drive.applySetpoint(sp, rig.t);
    benchmark::DoNotOptimize(r.applied);
  }
}
BENCHMARK(BM_MotorApplySetpoint);

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  bool realtime = false;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--loop-seconds=", 15) == 0) {
      seconds = std::atof(argv[i] + 15);
    } else if (std::strcmp(argv[i], "--realtime") == 0) {
      realtime = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (seconds > 0) runLoop(seconds, realtime);
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
