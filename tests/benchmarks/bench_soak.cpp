// Issue 12's soak: the paced closed-loop bench (plant with cameras, rotamag-localization, field planner, coil drive;
// wall clock, as on a rig) holds a hover for an hour while each service process is sampled every 10 s by its PID -
// VmRSS, open fds, threads, the /dev/shm files it maps and their size - with the services' health counters
// (deadline_missed:*, liveliness_lost:*, the drive's stream and watchdog, the planner's rejections), the setpoints'
// header.seq gaps at a reader here and the hover's error against its goal. The logic is
// tests/integration/support/soak.{h,cpp}, shared with tests/integration/soak_test.cpp (5 min in the suite).
//
//   bench_soak [--seconds N] [--warmup S] [--period P] [--domain D] [--out DIR]
//
// --seconds: hover in all, warm-up included (default 3600); --warmup: not judged (default 60); --period: between
// samples (default 10); --domain: ROTAMAG_DOMAIN_ID (default: the environment's, else 90 + pid % 10); --out: CSV
// files of the samples (samples.csv, windows.csv, counters.csv) and the services' logs (default soak-out).
// Prints a line per sample and a summary table; exit 0 if every criterion holds, 1 if one fails, 2 on bad
// arguments. Ctrl-C ends the run early with the summary of what was sampled. Results: docs/reliability.md "Soak".
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/bench_stack.h"
#include "support/soak.h"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

[[noreturn]] void usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s [--seconds N] [--warmup S] [--period P] [--domain D] [--out DIR]\n", argv0);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rotamag::testing;
  soak::Options o;
  o.out_dir = "soak-out";
  std::string domain;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(argv[0]);
    const std::string v = argv[++i];
    try {
      if (a == "--seconds") o.seconds = std::stod(v);
      else if (a == "--warmup") o.warmup = std::stod(v);
      else if (a == "--period") o.period = std::stod(v);
      else if (a == "--domain") domain = std::to_string(std::stoi(v));
      else if (a == "--out") o.out_dir = v;
      else usage(argv[0]);
    } catch (const std::exception&) {
      usage(argv[0]);
    }
  }
  if (!(o.seconds > 0) || !(o.warmup >= 0 && o.warmup < o.seconds) || !(o.period >= 1 && o.period <= o.seconds))
    usage(argv[0]);
  if (!domain.empty()) ::setenv("ROTAMAG_DOMAIN_ID", domain.c_str(), 1);
  if (std::getenv("ROTAMAG_DOMAIN_ID") == nullptr)
    ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(90 + ::getpid() % 10).c_str(), 1);
  std::filesystem::create_directories(o.out_dir);
  o.out_dir = std::filesystem::absolute(o.out_dir).string();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  std::printf("[soak] domain %s, %.0f s (warm-up %.0f s), a sample every %.0f s, CSV in %s\n",
              std::getenv("ROTAMAG_DOMAIN_ID"), o.seconds, o.warmup, o.period, o.out_dir.c_str());
  int rc = 1;
  try {
    BenchStack s(soak::stackOptions("bench_soak"));
    s.waitReady(30.0);
    const soak::Report r = soak::run(s, o, {}, &g_stop);
    soak::printSummary(r, stdout);
    rc = r.passed() ? 0 : 1;
    // The services' logs beside the CSV files (the stack's scratch folder is rewritten by the next run).
    for (const char* name : {"plant", "drive", "planner", "localization"})
      if (ServiceProcess* p = s.service(name))
        std::filesystem::copy_file(p->logPath(), o.out_dir + "/" + name + ".log",
                                   std::filesystem::copy_options::overwrite_existing);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_soak: %s\n", e.what());
    rc = 1;
  }
  return rc;
}
