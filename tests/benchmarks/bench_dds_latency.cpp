// Round-trip latency through the rotamag DDS layer (Node / Writer / Reader, default loopback profile).
// Self-timed ping-pong: node "ping" writes a small VelocityCommand, node "echo" writes it back from its reader
// callback; the time from write() to the pong's arrival at the waiting thread is one round trip (one-way ≈ RTT/2).
//
//   bench_dds_latency [--iterations N] [--role stream|command] [--processes 1|2] [--profile NAME]
//     --profile: participant profile (ROTAMAG_DDS_PARTICIPANT_PROFILE), e.g. rotamag.participant.secure; a secure
//       profile uses the identity ROTAMAG_SECURITY_IDENTITY (default latency-bench, role latency; docs/security.md)
//     --processes 1: both Nodes in this process (intra-process delivery)
//     --processes 2: the echo Node in a forked child (SHM / data-sharing between processes, as services run)
// Domain: ROTAMAG_DOMAIN_ID if set, else 200 + pid % 31 so it never disturbs a bench on domain 0.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "rotamag/dds/node.h"
#include "rotamag/msg/device.h"
#include "rotamag/msg/devicePubSubTypes.h"

using rotamag::dds::Node;
using rotamag::msg::VelocityCommand;
using rotamag::msg::VelocityCommandPubSubType;
using namespace std::chrono_literals;

namespace {

struct Options {
  int iterations = 10000;
  std::string role = "stream";
  int processes = 1;
  std::string profile;  // empty: ROTAMAG_DDS_PARTICIPANT_PROFILE or the default
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--iterations" || a == "-n") {
      o.iterations = std::stoi(next());
    } else if (a == "--role") {
      o.role = next();
    } else if (a == "--processes") {
      o.processes = std::stoi(next());
    } else if (a == "--profile") {
      o.profile = next();
    } else {
      std::fprintf(stderr, "usage: %s [--iterations N] [--role stream|command] [--processes 1|2] [--profile NAME]\n", argv[0]);
      std::exit(2);
    }
  }
  if (o.iterations < 1 || (o.processes != 1 && o.processes != 2)) {
    std::fprintf(stderr, "bad arguments\n");
    std::exit(2);
  }
  return o;
}

// The echo side: every ping goes straight back on the pong topic; a ping with device_id "stop" ends it.
struct Echo {
  Node node;
  std::unique_ptr<rotamag::dds::Writer<VelocityCommand>> pong;
  std::unique_ptr<rotamag::dds::Reader<VelocityCommand>> ping;
  Echo(const std::string& ping_topic, const std::string& pong_topic, const std::string& role)
      : node("bench-echo-" + std::to_string(::getpid())) {
    pong = node.makeWriter<VelocityCommandPubSubType>(pong_topic, role);
    ping = node.makeReader<VelocityCommandPubSubType>(
        ping_topic, role, [this](const VelocityCommand& s, const eprosima::fastdds::dds::SampleInfo&) {
          VelocityCommand back = s;  // keeps the sender's stamp
          pong->write(back);
          if (s.device_id().to_string() == "stop") rotamag::dds::shutdown::request();
        });
  }
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  if (std::getenv("ROTAMAG_DOMAIN_ID") == nullptr) {
    ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(200 + ::getpid() % 31).c_str(), 1);
  }
  if (!opt.profile.empty()) ::setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", opt.profile.c_str(), 1);
  // Both sides share one enrolled identity under a secure profile (its node names carry the pid).
  if (std::getenv("ROTAMAG_SECURITY_IDENTITY") == nullptr) ::setenv("ROTAMAG_SECURITY_IDENTITY", "latency-bench", 1);
  const std::string suffix = std::to_string(::getpid());
  const std::string ping_topic = "rotamag/bench/ping/" + suffix;
  const std::string pong_topic = "rotamag/bench/pong/" + suffix;

  pid_t child = -1;
  std::unique_ptr<Echo> local_echo;
  if (opt.processes == 2) {
    child = ::fork();  // before any DDS object exists in this process
    if (child < 0) {
      std::perror("fork");
      return 1;
    }
    if (child == 0) {
      Echo echo(ping_topic, pong_topic, opt.role);
      while (!rotamag::dds::shutdown::waitFor(100ms)) {
        if (::getppid() == 1) break;  // parent died
      }
      std::this_thread::sleep_for(100ms);  // let the last pong leave
      return 0;
    }
  } else {
    local_echo = std::make_unique<Echo>(ping_topic, pong_topic, opt.role);
  }

  Node node("bench-ping-" + suffix);
  auto ping = node.makeWriter<VelocityCommandPubSubType>(ping_topic, opt.role);
  auto pong = node.makeReader<VelocityCommandPubSubType>(pong_topic, opt.role);
  if (!ping->waitForMatch(10s) || !pong->waitForMatch(10s)) {
    std::fprintf(stderr, "no match between ping and echo nodes\n");
    if (child > 0) ::kill(child, SIGTERM);
    return 1;
  }
  std::this_thread::sleep_for(300ms);  // both sides matched both topics

  const int warmup = std::min(500, opt.iterations / 10 + 1);
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(opt.iterations));
  int lost = 0;
  VelocityCommand s;
  s.device_id("bench");
  for (int i = 0; i < warmup + opt.iterations; ++i) {
    const uint64_t before = pong->received();
    s.header().stamp_ns(0);
    const auto t0 = std::chrono::steady_clock::now();
    ping->write(s);
    auto got = pong->waitForSample(1s, before);
    const auto t1 = std::chrono::steady_clock::now();
    if (!got) {
      ++lost;  // best effort may drop; a lost round is not timed
      continue;
    }
    if (i >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }

  s.device_id("stop");
  ping->write(s);
  if (child > 0) {
    int status = 0;
    for (int k = 0; k < 50; ++k) {
      if (::waitpid(child, &status, WNOHANG) == child) {
        child = -1;
        break;
      }
      std::this_thread::sleep_for(100ms);
    }
    if (child > 0) {
      ::kill(child, SIGTERM);
      ::waitpid(child, &status, 0);
    }
  }
  if (rtt_us.empty()) {
    std::fprintf(stderr, "no round trip completed\n");
    return 1;
  }
  const double p50 = percentile(rtt_us, 0.50);
  const double p99 = percentile(rtt_us, 0.99);
  std::printf("bench_dds_latency role=%s processes=%d profile=%s iterations=%zu lost=%d\n", opt.role.c_str(),
              opt.processes, rotamag::dds::participantProfile().c_str(), rtt_us.size(), lost);
  std::printf("  round trip  p50 %8.1f us   p99 %8.1f us   min %8.1f us   max %8.1f us\n", p50, p99,
              *std::min_element(rtt_us.begin(), rtt_us.end()), *std::max_element(rtt_us.begin(), rtt_us.end()));
  std::printf("  one-way     p50 %8.1f us   p99 %8.1f us   (half the round trip)\n", p50 / 2.0, p99 / 2.0);
  std::printf("  round trip  p90 %8.1f us   p95 %8.1f us   p99.9 %8.1f us\n", percentile(rtt_us, 0.90),
              percentile(rtt_us, 0.95), percentile(rtt_us, 0.999));
  return 0;
}
