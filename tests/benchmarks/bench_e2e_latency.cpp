// End-to-end latency of the closed loop on the simulated bench: from a camera frame's time stamp (its exposure
// instant) to the coil command that reflects it, with the stages in between, next to the raw Fast DDS one-way
// latency measured in the same run, under the same load (docs/performance.md).
//
//   bench_e2e_latency [--duration S] [--fps F] [--ping-rate HZ] [--json FILE]
//
// It starts the whole stack as real processes (plant simulator with cameras, rotamag-localization, field
// planner, coil drive; the integration tests' BenchStack) on its own DDS domain, sends a hover goal at the
// swimmer's position so the planner runs closed loop, and follows the provenance stamps:
//   frame stamp -> DevicePose.frame_stamp_ns (localization) -> RotatingFieldSetpoint.source_frame_stamp_ns
//   (planner) -> CoilCommand.source_frame_stamp_ns (drive: the first command after it applied the setpoint).
// All stamps are CLOCK_REALTIME on this host, so differences between processes need no clock sync.
// Raw DDS: a forked process (created before any DDS object) writes small samples (a VelocityCommand, role
// "stream") at --ping-rate and frame-sized ones (640x480 mono8 CameraFrame, role "frame") at --fps on bench-only
// topics; this process takes arrival - source stamp.
// Domain: ROTAMAG_DOMAIN_ID if set, else 200 + pid % 31.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "rotamag/dds/node.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "support/bench_stack.h"

namespace rotamag {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kPingTopic = "rotamag/bench/ping";
constexpr const char* kPingFrameTopic = "rotamag/bench/ping_frame";

struct Options {
  double duration = 30;    // [s] of closed loop recorded
  double fps = 30;         // camera frame rate
  double ping_rate = 200;  // [Hz] small raw-DDS samples
  std::string json;
};

[[noreturn]] void usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s [--duration S] [--fps F] [--ping-rate HZ] [--json FILE]\n", argv0);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(argv[0]);
    const std::string v = argv[++i];
    try {
      if (a == "--duration") o.duration = std::stod(v);
      else if (a == "--fps") o.fps = std::stod(v);
      else if (a == "--ping-rate") o.ping_rate = std::stod(v);
      else if (a == "--json") o.json = v;
      else usage(argv[0]);
    } catch (const std::exception&) {
      usage(argv[0]);
    }
  }
  if (!(o.duration > 0 && o.duration < 3600) || !(o.fps > 0 && o.fps <= 240) || !(o.ping_rate > 0 && o.ping_rate <= 5000))
    usage(argv[0]);
  return o;
}

// The raw-DDS source, in a forked child: small samples at ping_rate, a frame-sized one every 1/fps.
int runPingSource(const Options& opt) {
  dds::shutdown::install();
  dds::Node node("bench-e2e-ping");
  auto small = node.makeWriter<msg::VelocityCommandPubSubType>(kPingTopic, "stream");
  auto big = node.makeWriter<msg::CameraFramePubSubType>(kPingFrameTopic, "frame");
  msg::VelocityCommand s;
  s.device_id("ping");
  msg::CameraFrame f;
  f.camera_id("ping");
  f.width(640);
  f.height(480);
  f.encoding("mono8");
  f.data().assign(640 * 480, 200);
  const auto period = std::chrono::duration<double>(1.0 / opt.ping_rate);
  const int frame_every = std::max(1, static_cast<int>(opt.ping_rate / opt.fps + 0.5));
  auto next = Clock::now();
  for (long k = 0; !dds::shutdown::requested() && ::getppid() != 1; ++k) {
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
    s.header().stamp_ns(dds::nowNs());
    small->write(s);
    if (k % frame_every == 0) {
      f.header().stamp_ns(dds::nowNs());
      big->write(f);
    }
  }
  return 0;
}

struct Stats {
  size_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0;  // [ms]
};

Stats stats(std::vector<double> v_ms) {
  Stats s;
  s.n = v_ms.size();
  if (v_ms.empty()) return s;
  std::sort(v_ms.begin(), v_ms.end());
  auto at = [&](double p) { return v_ms[std::min(v_ms.size() - 1, static_cast<size_t>(p * (v_ms.size() - 1) + 0.5))]; };
  s.p50 = at(0.5);
  s.p90 = at(0.9);
  s.p99 = at(0.99);
  s.max = v_ms.back();
  return s;
}

// What happened to one camera frame on its way to the coils (ns stamps, 0 = not seen).
struct Trace {
  int64_t pose_stamp = 0;        // localization published its pose
  double processing = 0;         // [s] localization's own processing latency (frame arrival -> publication)
  int64_t setpoint_stamp = 0;    // planner published the first setpoint computed from that pose
  int64_t command_stamp = 0;     // drive wrote the first command after applying that setpoint
  int64_t command_arrival = 0;   // that command arrived here (as at the amplifier bridge)
};

int runBench(const Options& opt, pid_t ping_child) {
  testing::StackOptions so;
  so.sim_clock = false;  // latency is a wall-clock measurement: the paced stack
  so.name = "bench_e2e_latency";
  so.start_localization = true;
  so.camera_frame_rate = opt.fps;
  testing::BenchStack stack(so);
  stack.waitReady(60.0);

  std::mutex mutex;
  bool recording = false;
  std::map<int64_t, Trace> traces;  // by frame stamp
  int64_t last_command_source = 0;
  std::vector<double> small_ms, big_ms;

  dds::Node& node = stack.node();
  auto pose_reader = node.makeReader<msg::DevicePosePubSubType>(
      dds::topic::kDevicePose, "stream", [&](const msg::DevicePose& p, const auto&) {
        if (p.device_id().to_string() != "swimmer1") return;
        std::lock_guard<std::mutex> lock(mutex);
        if (!recording) return;
        Trace& t = traces[p.frame_stamp_ns()];
        t.pose_stamp = p.header().stamp_ns();
        t.processing = p.processing_latency();
      });
  auto setpoint_reader = node.makeReader<msg::RotatingFieldSetpointPubSubType>(
      dds::topic::kFieldSetpoint, "setpoint", [&](const msg::RotatingFieldSetpoint& sp, const auto&) {
        if (sp.source_frame_stamp_ns() == 0) return;
        std::lock_guard<std::mutex> lock(mutex);
        if (!recording) return;
        auto it = traces.find(sp.source_frame_stamp_ns());
        if (it != traces.end() && it->second.setpoint_stamp == 0) it->second.setpoint_stamp = sp.header().stamp_ns();
      });
  auto command_reader = node.makeReader<msg::CoilCommandPubSubType>(
      dds::topic::kCoilCommand, "stream", [&](const msg::CoilCommand& c, const auto&) {
        const int64_t arrival = dds::nowNs();
        const int64_t src = c.source_frame_stamp_ns();
        std::lock_guard<std::mutex> lock(mutex);
        if (!recording || src == 0 || src == last_command_source) return;
        last_command_source = src;
        auto it = traces.find(src);
        if (it != traces.end() && it->second.command_stamp == 0) {
          it->second.command_stamp = c.header().stamp_ns();
          it->second.command_arrival = arrival;
        }
      });
  auto small_reader = node.makeReader<msg::VelocityCommandPubSubType>(
      kPingTopic, "stream", [&](const msg::VelocityCommand& s, const auto&) {
        const double ms = (dds::nowNs() - s.header().stamp_ns()) * 1e-6;
        std::lock_guard<std::mutex> lock(mutex);
        if (recording) small_ms.push_back(ms);
      });
  auto big_reader = node.makeReader<msg::CameraFramePubSubType>(
      kPingFrameTopic, "frame", [&](const msg::CameraFrame& f, const auto&) {
        const double ms = (dds::nowNs() - f.header().stamp_ns()) * 1e-6;
        std::lock_guard<std::mutex> lock(mutex);
        if (recording) big_ms.push_back(ms);
      });
  if (!command_reader->waitForMatch(10s) || !small_reader->waitForMatch(10s) || !big_reader->waitForMatch(10s))
    throw std::runtime_error("bench readers did not match their writers\n" + stack.logs());

  // Closed loop: hover open loop while the localization settles, then hold the swimmer where it is (a
  // one-waypoint path), re-sent as an operator would until the planner has a fresh pose and takes it.
  stack.sendVelocity(Vec3::Zero());
  std::this_thread::sleep_for(2s);
  bool position_mode = false;
  for (int attempt = 0; attempt < 10 && !position_mode; ++attempt) {
    const auto pose = stack.latestPose();
    if (pose) stack.sendPath({{Vec3(pose->position().x(), pose->position().y(), pose->position().z()), 0.0}});
    const auto until = Clock::now() + 1s;
    while (Clock::now() < until && !position_mode) {
      const auto st = stack.latestPlanner();
      position_mode = st && st->mode() == msg::PLANNER_POSITION;
      std::this_thread::sleep_for(20ms);
    }
  }
  if (!position_mode) throw std::runtime_error("planner did not enter position mode\n" + stack.logs());
  std::this_thread::sleep_for(1s);  // settle

  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = true;
  }
  std::printf("recording %.0f s of closed loop at %.0f fps...\n", opt.duration, opt.fps);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(opt.duration));
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = false;
  }
  ::kill(ping_child, SIGTERM);

  // Stages per frame [ms].
  std::vector<double> to_pose, proc, pose_to_sp, sp_to_cmd, total, total_arrival;
  size_t localized = 0, reflected = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [frame, t] : traces) {
      if (t.pose_stamp == 0) continue;  // a setpoint-only entry cannot happen (find above); be safe
      ++localized;
      to_pose.push_back((t.pose_stamp - frame) * 1e-6);
      proc.push_back(t.processing * 1e3);
      if (t.setpoint_stamp == 0) continue;
      pose_to_sp.push_back((t.setpoint_stamp - t.pose_stamp) * 1e-6);
      if (t.command_stamp == 0) continue;
      ++reflected;
      sp_to_cmd.push_back((t.command_stamp - t.setpoint_stamp) * 1e-6);
      total.push_back((t.command_stamp - frame) * 1e-6);
      total_arrival.push_back((t.command_arrival - frame) * 1e-6);
    }
  }
  struct Row {
    const char* what;
    Stats s;
  };
  std::lock_guard<std::mutex> lock(mutex);
  const std::vector<Row> rows = {
      {"frame stamp -> pose published (render, frame transport, localization)", stats(to_pose)},
      {"  of which localization processing (frame arrival -> publication)", stats(proc)},
      {"pose published -> setpoint published (DDS + planner tick)", stats(pose_to_sp)},
      {"setpoint published -> coil command written (DDS + drive tick)", stats(sp_to_cmd)},
      {"**frame stamp -> coil command written**", stats(total)},
      {"frame stamp -> coil command received (amplifier side)", stats(total_arrival)},
      {"raw DDS one-way, small sample (stream), same run", stats(small_ms)},
      {"raw DDS one-way, 640x480 frame (data-sharing), same run", stats(big_ms)},
  };
  std::printf("\n%zu frames localized, %zu reflected in a coil command (planner %s)\n", localized, reflected,
              "50 Hz, latest pose");
  std::printf("| stage | n | p50 [ms] | p90 [ms] | p99 [ms] | max [ms] |\n|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f |\n", r.what, r.s.n, r.s.p50, r.s.p90, r.s.p99, r.s.max);
  if (!opt.json.empty()) {
    nlohmann::json j;
    j["fps"] = opt.fps;
    j["duration_s"] = opt.duration;
    j["frames_localized"] = localized;
    j["frames_reflected"] = reflected;
    for (const Row& r : rows)
      j["stages"].push_back({{"stage", r.what}, {"n", r.s.n}, {"p50_ms", r.s.p50}, {"p90_ms", r.s.p90},
                             {"p99_ms", r.s.p99}, {"max_ms", r.s.max}});
    std::ofstream(opt.json) << j.dump(2) << "\n";
  }
  if (reflected == 0) {
    std::fprintf(stderr, "no frame was traced to a coil command\n%s", stack.logs().c_str());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace rotamag

int main(int argc, char** argv) {
  const rotamag::Options opt = rotamag::parse(argc, argv);
  if (std::getenv("ROTAMAG_DOMAIN_ID") == nullptr)
    ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(200 + ::getpid() % 31).c_str(), 1);
  for (const auto& [k, v] : rotamag::testing::ddsEnvironment()) ::setenv(k.c_str(), v.c_str(), 1);  // both processes
  const pid_t child = ::fork();  // before any DDS object exists in this process
  if (child < 0) {
    std::perror("fork");
    return 1;
  }
  if (child == 0) return rotamag::runPingSource(opt);
  int rc = 1;
  try {
    rc = rotamag::runBench(opt, child);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_e2e_latency: %s\n", e.what());
  }
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  return rc;
}
