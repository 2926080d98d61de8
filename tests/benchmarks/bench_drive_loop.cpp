// Coil-drive loop benchmark.
//  1. Self-timed: the real DriveController ticking at rate_hz (1 kHz) under PeriodicLoop (clock_nanosleep
//     TIMER_ABSTIME on CLOCK_MONOTONIC) into a RecordingCoilPort for ~5 s, setpoints at 100 Hz with a slowly
//     turning axis: period error p50/p99/max, wake latency, overruns, tick compute time.
//  2. Google Benchmark: one tick (steady rotation, axis turning), setpoint application, synthesiser step.
// Options: --loop-seconds=S (default 5, 0 skips part 1), --realtime (try SCHED_FIFO), plus Google Benchmark's.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive_core/loop_timing.h"
#include "rotamag/drive/recording_coil_port.h"

namespace {

using namespace rotamag::drive;
using rotamag::kPi;
using rotamag::Vec3;

FieldSetpoint setpointAt(double t) {
  FieldSetpoint sp;
  sp.device_id = "helix0";
  // Axis precessing at 0.5 rad/s about z, 45 degrees up: continuous axis turns inside the rate limit.
  sp.axis = Vec3(std::cos(0.5 * t), std::sin(0.5 * t), 1.0).normalized();
  sp.angular_velocity = 2 * kPi * 15;
  sp.magnitude = 0.010;
  return sp;
}

void runLoop(double seconds, bool realtime) {
  const rotamag::CoilConfig coils = rotamag::defaultCoilConfig();
  const DriveConfig cfg;
  const rotamag::FieldAllocator allocator = makeDriveAllocator(coils, cfg);
  RecordingCoilPort port;
  DriveController drive(cfg, allocator, port);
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
    if (k % setpoint_every == 0) drive.applySetpoint(setpointAt(now - t0), now);
    drive.tick(now);
    drive.takeEvents(events);
    compute.record((monotonicNs() - c0) * 1e-9);
  }
  const double elapsed = loop.ticks() > 0 ? (monotonicNs() * 1e-9 - t0) : 0;
  std::printf("drive loop %.1f s: %llu ticks (%.1f Hz achieved), mode %s, %llu port writes, hard clamps %llu\n",
              seconds, static_cast<unsigned long long>(loop.ticks()), loop.ticks() / std::max(elapsed, 1e-9),
              modeName(drive.mode()), static_cast<unsigned long long>(port.writes()),
              static_cast<unsigned long long>(drive.status().hard_clamps));
  std::printf("  period error  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", loop.periodError().quantile(0.5) * 1e6,
              loop.periodError().quantile(0.99) * 1e6, loop.periodError().max() * 1e6);
  std::printf("  wake latency  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", loop.wakeLatency().quantile(0.5) * 1e6,
              loop.wakeLatency().quantile(0.99) * 1e6, loop.wakeLatency().max() * 1e6);
  std::printf("  tick compute  p50 %8.1f us  p99 %8.1f us  max %8.1f us (1 us bins)\n", compute.quantile(0.5) * 1e6,
              compute.quantile(0.99) * 1e6, compute.max() * 1e6);
  std::printf("  overruns %llu\n", static_cast<unsigned long long>(loop.overruns()));
}

struct Rig {
  Rig() : allocator(makeDriveAllocator(rotamag::defaultCoilConfig(), cfg)), drive(cfg, allocator, port) {}
  DriveConfig cfg;
  rotamag::FieldAllocator allocator;
  RecordingCoilPort port;
  DriveController drive;
  double t = 0;
  void tick() {
    t += 1e-3;
    drive.tick(t);
  }
};

void BM_DriveTickSteady(benchmark::State& state) {
  Rig rig;
  FieldSetpoint sp = setpointAt(0);
  sp.axis = Vec3(1, 1, 1).normalized();
  rig.drive.applySetpoint(sp, 0);
  for (int k = 0; k < 1000; ++k) rig.tick();
  int k = 0;
  for (auto _ : state) {
    if (++k % 100 == 0) rig.drive.applySetpoint(sp, rig.t);  // heartbeat
    rig.tick();
    benchmark::DoNotOptimize(rig.port.last().currents);
  }
}
BENCHMARK(BM_DriveTickSteady);

void BM_DriveTickAxisTurning(benchmark::State& state) {
  Rig rig;
  int k = 0;
  for (auto _ : state) {
    if (k++ % 10 == 0) rig.drive.applySetpoint(setpointAt(rig.t * 20), rig.t);  // axis always turning
    rig.tick();
    benchmark::DoNotOptimize(rig.port.last().currents);
  }
}
BENCHMARK(BM_DriveTickAxisTurning);

void BM_ApplySetpoint(benchmark::State& state) {
  Rig rig;
  FieldSetpoint sp = setpointAt(0.3);
  for (auto _ : state) {
    SetpointResult r = rig.drive.applySetpoint(sp, rig.t);
    benchmark::DoNotOptimize(r.applied);
  }
}
BENCHMARK(BM_ApplySetpoint);

void BM_SynthesizerStep(benchmark::State& state) {
  rotamag::RotatingFieldSynthesizer s;
  s.setTarget(Vec3(1, 2, 3).normalized(), 100.0, 0.01);
  for (auto _ : state) {
    s.step(1e-3);
    benchmark::DoNotOptimize(s.field());
  }
}
BENCHMARK(BM_SynthesizerStep);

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
