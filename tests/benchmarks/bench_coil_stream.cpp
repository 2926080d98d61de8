// The latency cost of streamed output (docs/drive.md "Streamed output", docs/performance.md):
//  1. Transport: a CoilCommand carrying a schedule of N samples (N = 0: the plain command) ping-ponged between two
//     processes over the default loopback/SHM profile (role stream, as the drive publishes it): round trip p50/p99,
//     one-way = half. The samples ride in the same message, so a setpoint change reaches the amplifiers with the
//     next command, as before; what streaming adds is this transport time and the tick's lookahead (part 2).
//  2. Google Benchmark: one coil-drive tick writing plain frames vs a 120-sample schedule (the lookahead).
//
//   bench_coil_stream [--iterations N] [--samples N (default 121, 0 = plain)] [--skip-transport] [Google Benchmark
//   options]; compare `--samples 0` with the default.
// Domain: ROTAMAG_DOMAIN_ID if set, else 200 + pid % 31.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/dds/node.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/recording_coil_port.h"
#include "rotamag/msg/coilPubSubTypes.h"

using rotamag::dds::Node;
using rotamag::msg::CoilCommand;
using rotamag::msg::CoilCommandPubSubType;
using namespace std::chrono_literals;

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

int transport(int iterations, int samples) {
  if (std::getenv("ROTAMAG_DOMAIN_ID") == nullptr)
    ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(200 + ::getpid() % 31).c_str(), 1);
  const std::string suffix = std::to_string(::getpid());
  const std::string ping_topic = "rotamag/bench/coil_ping/" + suffix, pong_topic = "rotamag/bench/coil_pong/" + suffix;
  const pid_t child = ::fork();  // before any DDS object exists in this process
  if (child < 0) return 1;
  if (child == 0) {
    Node node("bench-coil-echo-" + std::to_string(::getpid()));
    auto pong = node.makeWriter<CoilCommandPubSubType>(pong_topic, "stream");
    auto ping = node.makeReader<CoilCommandPubSubType>(
        ping_topic, "stream", [&](const CoilCommand& s, const eprosima::fastdds::dds::SampleInfo&) {
          CoilCommand back;  // a plain pong: only the ping's size is measured
          back.enabled(s.enabled());
          pong->write(back);
          if (!s.enabled()) rotamag::dds::shutdown::request();
        });
    while (!rotamag::dds::shutdown::waitFor(100ms))
      if (::getppid() == 1) break;
    std::this_thread::sleep_for(100ms);
    return 0;
  }
  Node node("bench-coil-ping-" + suffix);
  auto ping = node.makeWriter<CoilCommandPubSubType>(ping_topic, "stream");
  auto pong = node.makeReader<CoilCommandPubSubType>(pong_topic, "stream");
  if (!ping->waitForMatch(10s) || !pong->waitForMatch(10s)) {
    std::fprintf(stderr, "no match\n");
    ::kill(child, SIGTERM);
    return 1;
  }
  std::this_thread::sleep_for(300ms);
  CoilCommand c;
  c.enabled(true);
  c.schedule_period(samples > 0 ? 1e-3 : 0.0);
  c.safe_ramp_time(samples > 0 ? 0.02 : 0.0);
  c.schedule().resize(static_cast<std::size_t>(samples));
  for (int j = 0; j < samples; ++j)
    for (int k = 0; k < 3; ++k) {
      c.schedule()[j].current()[k] = std::sin(0.06 * j + k);
      c.schedule()[j].current_rate()[k] = 60 * std::cos(0.06 * j + k);
    }
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(iterations));
  int lost = 0;
  const int warmup = std::min(500, iterations / 10 + 1);
  for (int i = 0; i < warmup + iterations; ++i) {
    const uint64_t before = pong->received();
    const auto t0 = std::chrono::steady_clock::now();
    ping->write(c);
    auto got = pong->waitForSample(1s, before);
    const auto t1 = std::chrono::steady_clock::now();
    if (!got) {
      ++lost;
      continue;
    }
    if (i >= warmup) rtt.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  c.enabled(false);
  ping->write(c);
  int status = 0;
  for (int k = 0; k < 50 && ::waitpid(child, &status, WNOHANG) != child; ++k) std::this_thread::sleep_for(100ms);
  ::kill(child, SIGTERM);
  ::waitpid(child, &status, 0);
  if (rtt.empty()) return 1;
  std::printf("coil command with %d schedule samples (%zu bytes of samples), 2 processes, %zu round trips, %d lost\n",
              samples, static_cast<std::size_t>(samples) * 48, rtt.size(), lost);
  std::printf("  one-way p50 %7.1f us  p99 %7.1f us  (half the round trip; plain pong)\n", percentile(rtt, 0.5) / 2,
              percentile(rtt, 0.99) / 2);
  return 0;
}

using namespace rotamag::drive;

struct Rig {
  explicit Rig(bool stream) : allocator(makeDriveAllocator(rotamag::defaultCoilConfig(), cfg)), port(0), drive(make(stream)) {}
  DriveController make(bool stream) {
    if (stream) port.takeSchedules();
    return DriveController(cfg, allocator, port);
  }
  DriveConfig cfg;
  rotamag::FieldAllocator allocator;
  RecordingCoilPort port;
  DriveController drive;
  double t = 0;
};

void tickBench(benchmark::State& state, bool stream) {
  Rig rig(stream);
  FieldSetpoint sp;
  sp.device_id = "helix0";
  sp.axis = rotamag::Vec3(1, 1, 1).normalized();
  sp.angular_velocity = 2 * rotamag::kPi * 15;
  sp.magnitude = 0.010;
  rig.drive.applySetpoint(sp, 0);
  int k = 0;
  for (auto _ : state) {
    if (++k % 20 == 0) rig.drive.applySetpoint(sp, rig.t);  // the planner's 50 Hz heartbeat
    rig.t += 1e-3;
    rig.drive.tick(rig.t);
    benchmark::DoNotOptimize(rig.port.last().currents);
  }
  state.counters["samples"] = stream ? rig.port.lastSchedule().count : 1;
}
void BM_DriveTickPlainFrame(benchmark::State& state) { tickBench(state, false); }
void BM_DriveTickStreamed120ms(benchmark::State& state) { tickBench(state, true); }
BENCHMARK(BM_DriveTickPlainFrame);
BENCHMARK(BM_DriveTickStreamed120ms);

}  // namespace

int main(int argc, char** argv) {
  int iterations = 5000, samples = 121;  // one size per run: fork() only before any DDS object exists
  bool skip_transport = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iterations" && i + 1 < argc) {
      iterations = std::stoi(argv[++i]);
    } else if (a == "--samples" && i + 1 < argc) {
      samples = std::stoi(argv[++i]);
    } else if (a == "--skip-transport") {
      skip_transport = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!skip_transport) {
    if (samples < 0 || samples > 256 || transport(iterations, samples) != 0) return 1;
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
