#pragma once
// Test support: issue 12's soak. A paced closed-loop hover (BenchStack with cameras + localization) held for a long
// time while every `period` seconds each service process is sampled by its PID - resident memory, open file
// descriptors, threads, the shared memory it maps - together with the services' health counters (missed deadlines,
// lost liveliness, the drive's stream and watchdog, the planner's rejections), the setpoints' header.seq gaps as a
// reader in this process sees them, and the hover's error against its goal. One implementation for
// tests/benchmarks/bench_soak.cpp (1 h) and tests/integration/soak_test.cpp (5 min); docs/reliability.md "Soak".
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "bench_stack.h"

namespace rotamag::testing::soak {

// One process's resources now, from /proc/PID (its own entries only: other tests' segments in /dev/shm are not
// looked at).
struct ProcUsage {
  bool ok = false;          // the process's /proc entries were readable
  double rss_kb = 0;        // VmRSS
  double rss_anon_kb = 0;   // RssAnon: heap and stacks (what a leak grows)
  double rss_shmem_kb = 0;  // RssShmem: shared-memory pages touched so far (bounded by the segments' size)
  int fds = 0;              // entries of /proc/PID/fd
  int threads = 0;          // Threads
  int shm_files = 0;        // distinct files under /dev/shm/ in /proc/PID/maps (a "(deleted)" one counts apart)
  double shm_kb = 0;        // the address range those mappings cover
  double cpu_s = 0;         // utime + stime
};
ProcUsage readProcUsage(pid_t pid);

// Stalls of the machine itself: one thread per CPU, pinned to it, SCHED_FIFO above every service where permitted,
// sleeping 1 ms at a time; a wake-up later than `threshold` means that CPU ran nothing of ours for that long (no
// service can delay such a thread; the hypervisor can). Recorded on the steady clock.
struct Stall {
  double start = 0, end = 0;  // [s] steady clock
  int cpu = -1;
};
class StallWatch {
 public:
  explicit StallWatch(double threshold_s = 0.040);
  ~StallWatch();  // stops
  StallWatch(const StallWatch&) = delete;
  StallWatch& operator=(const StallWatch&) = delete;
  std::vector<Stall> stalls() const;
  bool realtime() const { return realtime_; }  // every watcher runs SCHED_FIFO
  int cpus() const { return static_cast<int>(threads_.size()); }

 private:
  struct Impl;
  Impl* impl_;
  std::vector<std::thread> threads_;
  bool realtime_ = true;
};

struct Options {
  double seconds = 3600;  // [s] of hover in all, warm-up included
  double warmup = 60;     // [s] first-use allocations, pools and caches; not judged
  double period = 10;     // [s] between samples (each sample closes one hover window)
  std::string out_dir;    // samples.csv, windows.csv, counters.csv there; empty = no files
  FILE* log = stdout;     // one "[soak]" line per sample; nullptr = quiet
};

// What is judged, and how much slack each criterion gets.
struct Limits {
  double growth_pct = 1.0;      // RSS less its shm pages, mapped shm size: the last third's mean over the first's
  int count_slack = 0;          // fds, threads, shm files: how many more the last third may show (see soak.cpp)
  double hover_bound = 50e-6;   // [m] max |p - goal| in every judged window (closed_loop_test.cpp's bound)
  uint64_t max_seq_gaps = 0;    // setpoints missing at this process's reader after warm-up
  // A counter that moves within this long after a machine stall of >= the stall watch's threshold is the machine's
  // (reported, not failed): health arrives at 1 Hz, so the stall and the count are up to a second and a bit apart.
  double attribution_window = 2.5;  // [s]
};

// The services of the stack and the name each publishes health under.
struct Service {
  std::string stack_name;   // BenchStack::service()
  std::string health_name;  // msg::Health.service
};
const std::vector<Service>& services();

struct Sample {
  double t = 0;                                  // [s] since the hold began
  std::map<std::string, pid_t> pid;              // per stack name
  std::map<std::string, ProcUsage> usage;
  std::map<std::string, std::map<std::string, uint64_t>> counters;  // per health name, the newest health
  std::map<std::string, size_t> counters_sent;   // how many counters that health carried (32 = at the bound)
  double hover_mean = 0, hover_max = 0;          // [m] |p - goal| over the window that ends here
  size_t truth_samples = 0;                      // ground-truth samples in the window
  double truth_max_gap = 0;                      // [s] longest wall-clock gap between them (a stalled plant)
  double setpoint_max_gap = 0;                   // [s] longest gap between setpoints arriving here, this window
  double machine_stall = 0;                      // [s] longest stall of the machine (StallWatch) in the window
  size_t poses = 0;                              // localized poses of swimmer1 in the window
  double pose_err_mean = 0, pose_err_max = 0;    // [m] |pose - ground truth at the frame's instant|
  uint64_t setpoints = 0;                        // setpoints received so far (cumulative)
  uint64_t seq_gaps = 0;                         // setpoints missing by header.seq so far (cumulative)
  uint64_t seq_backwards = 0;                    // a seq not above that writer's last (cumulative)
  size_t setpoint_writers = 0;
};

// One resource of one service after the warm-up: mean (and max) of the first and the last third of the samples.
// A judged health counter (deadline_missed:*, liveliness_lost:*, the drive's stream/watchdog, the rejections) that
// moved, as this process's health reader saw it, and whether a machine stall explains it.
struct CounterEvent {
  double t = 0;  // [s] steady clock, when the health carrying it arrived
  std::string service, counter;
  uint64_t delta = 0;
  bool excused = false;  // a machine stall ended within Limits::attribution_window before it
};

struct Growth {
  std::string service, resource;
  bool count = false;  // an integer resource (fds, threads, shm files), judged on the max of each third
  double first_mean = 0, last_mean = 0, first_max = 0, last_max = 0;
  double pct = 0;          // (last_mean - first_mean) / first_mean * 100
  double slope_per_h = 0;  // least-squares slope over every judged sample [unit/h]
};

struct Check {
  std::string name;
  bool pass = false;
  std::string detail;
  // Depends on the machine scheduling the paced stack in time (deadlines, liveliness, the drive's watchdog and
  // stream counters, the hover): judged by bench_soak on a quiet machine; the suite's soak, beside other tests on
  // two shared cores, reports them (docs/reliability.md "Soak": the VM's ~100 ms stalls and the plant's starvation).
  bool scheduling = false;
};

struct Report {
  Options options;
  Vec3 goal = Vec3::Zero();
  std::vector<Sample> samples;
  std::vector<Growth> growth;
  std::map<std::string, std::map<std::string, uint64_t>> counter_delta;  // after warm-up, per health name
  std::vector<CounterEvent> events;        // judged counters that moved after the warm-up
  std::vector<Stall> stalls;               // machine stalls after the warm-up
  bool stall_watch_realtime = false;
  double attribution_window = 0;           // [s] Limits::attribution_window of the run
  std::vector<Check> checks;
  bool interrupted = false;
  bool passed() const;
};

// Holds swimmer1 where it is (BenchStack `s`: paced, with localization, waitReady() done) and soaks. `stop`, if
// given, ends the run early (the report then covers what was sampled).
// The soaked stack: the paced closed-loop bench (wall clock, as on a rig) with cameras and the localization.
StackOptions stackOptions(const std::string& name);
Report run(BenchStack& s, const Options& o, const Limits& limits = {}, const std::atomic<bool>* stop = nullptr);

// The growth rows, counters and checks of `r` (computed by run()); exposed so that a test can judge a report.
std::vector<Growth> growthOf(const std::vector<Sample>& samples, double warmup);
std::vector<Check> judge(const Report& r, const Limits& limits, BenchStack& s);

// The summary table: per service and resource the thirds, growth and slope; counters; hover; checks.
void printSummary(const Report& r, FILE* out);

}  // namespace rotamag::testing::soak
