#include "soak.h"

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rotamag/dds/node.h"

namespace rotamag::testing::soak {

namespace {

bool readText(const std::string& path, std::string& out) {
  std::ifstream in(path);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// "Key:   123 kB" in /proc/PID/status.
double statusField(const std::string& status, const std::string& key) {
  const auto at = status.find("\n" + key + ":");
  if (at == std::string::npos) return 0;
  return std::atof(status.c_str() + at + key.size() + 2);
}

int countEntries(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return -1;
  int n = 0;
  while (dirent* e = ::readdir(d))
    if (e->d_name[0] != '.') ++n;
  ::closedir(d);
  return n;
}

double cpuSeconds(const std::string& stat) {
  const auto close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Counters that must not move after the warm-up, beyond every deadline_missed:* and liveliness_lost:*. Loop
// overruns, frame drops and the like are reported, not judged: on two shared cores they are the machine's.
const std::map<std::string, std::vector<std::string>>& mustStayCounters() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"coil-drive", {"stream_expired", "watchdog_trips", "inbox_dropped", "rejected_setpoints", "hard_clamps", "faults"}},
      {"field-planner", {"rejected_commands", "rejected_poses", "localization_lost", "velocity_timeouts"}},
      {"plant-sim", {"commands_rejected", "integrator_failures"}},
      {"localization", {}},
  };
  return m;
}

// Least-squares slope of (t, v) [v per s].
double slope(const std::vector<double>& t, const std::vector<double>& v) {
  const size_t n = t.size();
  if (n < 2) return 0;
  double mt = 0, mv = 0;
  for (size_t i = 0; i < n; ++i) mt += t[i], mv += v[i];
  mt /= n;
  mv /= n;
  double stt = 0, stv = 0;
  for (size_t i = 0; i < n; ++i) stt += (t[i] - mt) * (t[i] - mt), stv += (t[i] - mt) * (v[i] - mv);
  return stt > 0 ? stv / stt : 0;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// What the readers of this process see, written on the middleware's threads.
struct Watch {
  std::mutex mutex;
  std::map<std::string, std::map<std::string, uint64_t>> counters;  // newest health per service
  std::map<std::string, size_t> counters_sent;
  std::map<std::string, uint64_t> last_seq;  // per setpoint writer (GUID)
  uint64_t setpoints = 0, gaps = 0, backwards = 0;
  std::vector<CounterEvent> events;  // judged counters that moved, every one since this reader's first health
  std::chrono::steady_clock::time_point last_arrival{};
  double max_arrival_gap = 0;  // [s] since the last sample was taken
};

struct Csv {
  std::ofstream samples, windows, counters;
  void open(const std::string& dir) {
    if (dir.empty()) return;
    samples.open(dir + "/samples.csv");
    windows.open(dir + "/windows.csv");
    counters.open(dir + "/counters.csv");
    if (!samples || !windows || !counters) throw std::runtime_error("soak: cannot write CSV files in " + dir);
    samples << "t_s,service,pid,rss_kb,rss_anon_kb,rss_shmem_kb,fds,threads,shm_files,shm_kb,cpu_s\n";
    windows << "t_s,hover_mean_um,hover_max_um,truth_samples,truth_max_gap_ms,setpoint_max_gap_ms,machine_stall_ms,poses,pose_err_mean_um,pose_err_max_um,setpoints,seq_gaps,"
               "seq_backwards,setpoint_writers\n";
    counters << "t_s,service,counter,value\n";
  }
  void write(const Sample& s) {
    if (!samples.is_open()) return;
    for (const auto& [name, u] : s.usage)
      samples << s.t << ',' << name << ',' << s.pid.at(name) << ',' << u.rss_kb << ',' << u.rss_anon_kb << ','
              << u.rss_shmem_kb << ',' << u.fds << ',' << u.threads << ',' << u.shm_files << ',' << u.shm_kb << ','
              << u.cpu_s << '\n';
    windows << s.t << ',' << s.hover_mean * 1e6 << ',' << s.hover_max * 1e6 << ',' << s.truth_samples << ','
            << s.truth_max_gap * 1e3 << ',' << s.setpoint_max_gap * 1e3 << ',' << s.machine_stall * 1e3 << ',' << s.poses << ','
            << s.pose_err_mean * 1e6 << ',' << s.pose_err_max * 1e6 << ',' << s.setpoints << ',' << s.seq_gaps << ',' << s.seq_backwards << ',' << s.setpoint_writers << '\n';
    for (const auto& [svc, cs] : s.counters)
      for (const auto& [c, v] : cs) counters << s.t << ',' << svc << ',' << c << ',' << v << '\n';
    samples.flush();  // a long run interrupted keeps what it measured
    windows.flush();
    counters.flush();
  }
};

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool judgedCounter(const std::string& service, const std::string& c) {
  const auto& all = services();
  if (std::none_of(all.begin(), all.end(), [&](const Service& s) { return s.health_name == service; })) return false;
  if (startsWith(c, "deadline_missed:") || startsWith(c, "liveliness_lost:")) return true;
  const auto it = mustStayCounters().find(service);
  return it != mustStayCounters().end() && std::find(it->second.begin(), it->second.end(), c) != it->second.end();
}

}  // namespace

struct StallWatch::Impl {
  std::atomic<bool> stop{false};
  std::atomic<bool> all_fifo{true};
  mutable std::mutex mutex;
  std::vector<Stall> stalls;
};

StallWatch::StallWatch(double threshold_s) : impl_(new Impl) {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (cpus.empty()) cpus.push_back(-1);
  for (int cpu : cpus) {
    threads_.emplace_back([this, cpu, threshold_s] {
      if (cpu >= 0) {
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        ::pthread_setaffinity_np(::pthread_self(), sizeof one, &one);
      }
      sched_param sp{};
      sp.sched_priority = 90;  // above the drive's 80 and the planner's 60 (--realtime)
      if (::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp) != 0) impl_->all_fifo = false;
      double last = steadyNow();
      while (!impl_->stop.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const double now = steadyNow();
        if (now - last > threshold_s) {
          std::lock_guard<std::mutex> lock(impl_->mutex);
          impl_->stalls.push_back({last, now, cpu});
        }
        last = now;
      }
    });
  }
}

StallWatch::~StallWatch() {
  impl_->stop = true;
  for (auto& t : threads_) t.join();
  delete impl_;
}

std::vector<Stall> StallWatch::stalls() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stalls;
}

ProcUsage readProcUsage(pid_t pid) {
  ProcUsage u;
  const std::string dir = "/proc/" + std::to_string(pid);
  std::string status, maps, stat;
  if (!readText(dir + "/status", status) || !readText(dir + "/maps", maps)) return u;
  u.rss_kb = statusField(status, "VmRSS");
  u.rss_anon_kb = statusField(status, "RssAnon");
  u.rss_shmem_kb = statusField(status, "RssShmem");
  u.threads = static_cast<int>(statusField(status, "Threads"));
  u.fds = countEntries(dir + "/fd");
  if (readText(dir + "/stat", stat)) u.cpu_s = cpuSeconds(stat);
  // maps: "start-end perms offset dev inode   path"; the path starts at the first '/' after the inode.
  std::vector<std::string> files;
  std::istringstream lines(maps);
  std::string line;
  while (std::getline(lines, line)) {
    const auto path_at = line.find(" /dev/shm/");
    if (path_at == std::string::npos) continue;
    const std::string path = line.substr(path_at + 1);  // with " (deleted)" if unlinked: counted apart
    unsigned long long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%llx-%llx", &lo, &hi) == 2 && hi > lo) u.shm_kb += (hi - lo) / 1024.0;
    files.push_back(path);
  }
  std::sort(files.begin(), files.end());
  u.shm_files = static_cast<int>(std::unique(files.begin(), files.end()) - files.begin());
  u.ok = u.fds >= 0 && u.threads > 0;
  return u;
}

const std::vector<Service>& services() {
  static const std::vector<Service> v = {
      {"plant", "plant-sim"}, {"drive", "coil-drive"}, {"planner", "field-planner"}, {"localization", "localization"}};
  return v;
}

bool Report::passed() const {
  if (checks.empty()) return false;
  for (const Check& c : checks)
    if (!c.pass) return false;
  return true;
}

// The growth metric: after the warm-up, the judged samples split in thirds; a resource grows by
//   (mean of the last third - mean of the first third) / mean of the first third.
// Why thirds and means: single samples of VmRSS jitter (glibc's arenas grow and trim, the middleware's history
// pools fill on first use of a slot), so first-vs-last sample would judge two moments of that jitter; a third's mean
// averages over many of them, while a leak of constant rate r over a judged span D still shows as r * 2D/3 between
// the two means. The middle third is a buffer between the two. Integer resources (fds, threads, shm files) are
// judged on the max of each third: a leaked descriptor never closes, so the last third's max exceeds the first's,
// and a count that only returns to its level is not growth. The least-squares slope over every judged sample is
// printed beside it as the evidence of a trend.
std::vector<Growth> growthOf(const std::vector<Sample>& samples, double warmup) {
  std::vector<const Sample*> judged;
  for (const Sample& s : samples)
    if (s.t > warmup + 1e-9) judged.push_back(&s);
  std::vector<Growth> out;
  if (judged.size() < 3) return out;
  struct Resource {
    const char* name;
    bool count;
    double (*get)(const ProcUsage&);
  };
  static const Resource resources[] = {
      {"rss_kb", false, [](const ProcUsage& u) { return u.rss_kb; }},
      {"rss_noshm_kb", false, [](const ProcUsage& u) { return u.rss_kb - u.rss_shmem_kb; }},
      {"rss_anon_kb", false, [](const ProcUsage& u) { return u.rss_anon_kb; }},
      {"rss_shmem_kb", false, [](const ProcUsage& u) { return u.rss_shmem_kb; }},
      {"shm_kb", false, [](const ProcUsage& u) { return u.shm_kb; }},
      {"fds", true, [](const ProcUsage& u) { return static_cast<double>(u.fds); }},
      {"threads", true, [](const ProcUsage& u) { return static_cast<double>(u.threads); }},
      {"shm_files", true, [](const ProcUsage& u) { return static_cast<double>(u.shm_files); }},
  };
  for (const Service& svc : services()) {
    if (judged.front()->usage.count(svc.stack_name) == 0) continue;
    for (const Resource& r : resources) {
      Growth g;
      g.service = svc.stack_name;
      g.resource = r.name;
      g.count = r.count;
      std::vector<double> t, v;
      for (const Sample* s : judged) {
        auto it = s->usage.find(svc.stack_name);
        if (it == s->usage.end() || !it->second.ok) continue;
        t.push_back(s->t);
        v.push_back(r.get(it->second));
      }
      if (v.size() < 3) continue;
      const size_t k = std::max<size_t>(1, v.size() / 3);
      double fs = 0, ls = 0;
      g.first_max = g.last_max = -1e300;
      for (size_t i = 0; i < k; ++i) {
        fs += v[i];
        ls += v[v.size() - k + i];
        g.first_max = std::max(g.first_max, v[i]);
        g.last_max = std::max(g.last_max, v[v.size() - k + i]);
      }
      g.first_mean = fs / k;
      g.last_mean = ls / k;
      g.pct = g.first_mean > 0 ? (g.last_mean - g.first_mean) / g.first_mean * 100.0 : 0.0;
      g.slope_per_h = slope(t, v) * 3600.0;
      out.push_back(g);
    }
  }
  return out;
}

std::vector<Check> judge(const Report& r, const Limits& limits, BenchStack& s) {
  std::vector<Check> checks;
  const double warmup = r.options.warmup;
  size_t judged = 0;
  for (const Sample& x : r.samples) judged += x.t > warmup + 1e-9 ? 1 : 0;
  checks.push_back({"judged samples >= 3", judged >= 3,
                    std::to_string(judged) + " samples after the " + fmt("%.0f s warm-up", warmup)});

  for (const Service& svc : services()) {
    ServiceProcess* p = s.service(svc.stack_name);
    if (p == nullptr) continue;
    checks.push_back({svc.stack_name + " alive", p->running(), "pid " + std::to_string(p->pid())});
  }

  // Resources: RSS and mapped shm in percent; the counts in absolute terms.
  for (const Growth& g : r.growth) {
    // Resident memory is judged without its shared-memory pages (RssAnon + RssFile): RssShmem grows in steps as the
    // SHM transport's ring first reaches each page of a segment (measured: the plant 8.6 -> 10.7 MB over 10 min,
    // RssAnon flat), bounded by the mapped segments, whose size is judged flat below. VmRSS is shown beside it.
    if (g.resource == "rss_kb" || g.resource == "rss_anon_kb" || g.resource == "rss_shmem_kb") continue;
    Check c;
    c.name = g.service + " " + g.resource;
    if (g.count) {
      const double more = g.last_max - g.first_max;
      c.pass = more <= limits.count_slack;
      c.detail = fmt("max %.0f -> %.0f", g.first_max, g.last_max) + " (slack " + std::to_string(limits.count_slack) + ")";
    } else {
      c.pass = g.first_mean > 0 ? g.pct < limits.growth_pct : g.last_mean <= 0;
      c.detail = fmt("mean %.0f -> %.0f kB", g.first_mean, g.last_mean) + fmt(" (%+.2f %%, bound %.1f %%)", g.pct, limits.growth_pct);
    }
    checks.push_back(c);
  }

  // Health counters after the warm-up.
  for (const Service& svc : services()) {
    if (s.service(svc.stack_name) == nullptr) continue;
    const auto it = r.counter_delta.find(svc.health_name);
    const bool seen = it != r.counter_delta.end() && !r.samples.empty() && r.samples.back().counters.count(svc.health_name);
    checks.push_back({svc.health_name + " health seen", seen, seen ? "" : "no health sample received"});
    if (!seen) continue;
    // Every judged counter that moved: a failure unless a machine stall explains it (then reported). The events come
    // from successive health samples, so a sample this process missed merges two movements, it hides none.
    std::string timing, named, excused;
    for (const CounterEvent& e : r.events) {
      if (e.service != svc.health_name) continue;
      const std::string what = " " + e.counter + " +" + std::to_string(e.delta) + fmt(" at %.0f s", e.t);
      if (e.excused) excused += what;
      else if (startsWith(e.counter, "deadline_missed:") || startsWith(e.counter, "liveliness_lost:")) timing += what;
      else named += what;
    }
    auto detail = [&](const std::string& failed) {
      std::string d = failed.empty() ? "none after the warm-up" : failed;
      return failed.empty() && !excused.empty() ? d + " but the machine's (after a stall):" + excused : d;
    };
    checks.push_back({svc.health_name + " no deadline missed / liveliness lost", timing.empty(), detail(timing), true});
    if (!mustStayCounters().at(svc.health_name).empty())
      checks.push_back({svc.health_name + " stream/watchdog/rejection counters", named.empty(), detail(named), true});
    const size_t sent = r.samples.back().counters_sent.at(svc.health_name);
    checks.push_back({svc.health_name + " every counter visible", sent < 32,
                      std::to_string(sent) + " counters on health (health.idl holds 32: at 32 some are unseen)"});
  }

  // Setpoints: header.seq per writer at this process's reader.
  const Sample* base = nullptr;
  for (const Sample& x : r.samples)
    if (x.t <= warmup + 1e-9) base = &x;
  if (!r.samples.empty()) {
    const Sample& end = r.samples.back();
    const uint64_t gaps = end.seq_gaps - (base ? base->seq_gaps : 0);
    const uint64_t back = end.seq_backwards - (base ? base->seq_backwards : 0);
    const uint64_t got = end.setpoints - (base ? base->setpoints : 0);
    const double span = end.t - (base ? base->t : 0);
    checks.push_back({"setpoints: no seq gap", gaps <= limits.max_seq_gaps && back == 0,
                      std::to_string(gaps) + " missing, " + std::to_string(back) + " out of order of " +
                          std::to_string(got + gaps) + " (bound " + std::to_string(limits.max_seq_gaps) + ")"});
    checks.push_back({"setpoints flowing", span > 0 && got >= 10 * span,
                      fmt("%.1f per s received after the warm-up", span > 0 ? got / span : 0.0)});
  }

  // Hover: every judged window within the bound of the goal, but for windows with a machine stall (the field ramps
  // down when the drive's watchdog trips on a silent planner): those are reported.
  double worst = 0, worst_stalled = 0;
  size_t thin = 0, clean = 0, stalled = 0;
  for (const Sample& x : r.samples) {
    if (x.t <= warmup + 1e-9) continue;
    thin += x.truth_samples < 100 ? 1 : 0;  // the plant's ground truth is 220 Hz
    if (x.machine_stall > 0) {
      ++stalled;
      worst_stalled = std::max(worst_stalled, x.hover_max);
      continue;
    }
    ++clean;
    worst = std::max(worst, x.hover_max);
  }
  checks.push_back({"hover within bound", worst < limits.hover_bound && thin == 0 && clean >= 3,
                    fmt("max |p - goal| %.1f um (bound %.0f um)", worst * 1e6, limits.hover_bound * 1e6) + " in " +
                        std::to_string(clean) + " windows without a machine stall" +
                        (stalled ? fmt("; %.1f um max in the %.0f with one", worst_stalled * 1e6, stalled) : "") +
                        (thin ? ", " + std::to_string(thin) + " windows with < 100 ground-truth samples" : ""), true});
  return checks;
}

StackOptions stackOptions(const std::string& name) {
  StackOptions so;
  so.name = name;
  so.sim_clock = false;  // paced, as on a rig
  so.start_localization = true;
  return so;
}

Report run(BenchStack& s, const Options& o, const Limits& limits, const std::atomic<bool>* stop) {
  if (!(o.period > 0) || !(o.seconds > 0) || o.warmup < 0) throw std::invalid_argument("soak: bad options");
  Report r;
  r.options = o;
  Csv csv;
  csv.open(o.out_dir);

  Watch watch;
  auto health = s.node().makeReader<msg::HealthPubSubType>(
      dds::topic::kHealth, "state", [&watch](const msg::Health& h, const auto&) {
        const double now = steadyNow();
        const std::string svc = h.service().to_string();
        std::lock_guard<std::mutex> lock(watch.mutex);
        const bool known = watch.counters.count(svc) > 0;
        auto& m = watch.counters[svc];
        for (const auto& c : h.counters()) {
          const std::string name = c.name().to_string();
          const uint64_t before = m.count(name) ? m[name] : 0;
          if (known && c.value() > before && judgedCounter(svc, name))
            watch.events.push_back({now, svc, name, c.value() - before, false});
          m[name] = c.value();
        }
        watch.counters_sent[svc] = h.counters().size();
      });
  // The setpoints as the drive hears them: the same role (reliable, keep-last 4, exclusive ownership), one more
  // reader of the planner's writer. A gap in a writer's header.seq is a setpoint this reader never got.
  auto setpoints = s.node().makeReader<msg::RotatingFieldSetpointPubSubType>(
      dds::topic::kFieldSetpoint, "setpoint",
      [&watch](const msg::RotatingFieldSetpoint& sp, const eprosima::fastdds::dds::SampleInfo& info) {
        std::ostringstream guid;
        guid << info.sample_identity.writer_guid();
        const uint64_t seq = sp.header().seq();
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard<std::mutex> lock(watch.mutex);
        if (watch.setpoints > 0)
          watch.max_arrival_gap =
              std::max(watch.max_arrival_gap, std::chrono::duration<double>(now - watch.last_arrival).count());
        watch.last_arrival = now;
        ++watch.setpoints;
        auto [it, first] = watch.last_seq.emplace(guid.str(), seq);
        if (first) return;
        if (seq > it->second + 1) watch.gaps += seq - it->second - 1;
        if (seq <= it->second) ++watch.backwards;
        else it->second = seq;
      });
  if (!setpoints->waitForMatch(std::chrono::seconds(20)))
    throw std::runtime_error("soak: the planner's setpoints never matched this process's reader\n" + s.logs());

  StallWatch stall_watch(0.040);  // the setpoints' deadline, the shortest in the stack (topic_timing.cpp)
  r.stall_watch_realtime = stall_watch.realtime();
  r.attribution_window = limits.attribution_window;
  r.goal = holdWhereItIs(s, 3);
  const auto t0 = std::chrono::steady_clock::now();
  const double t0_steady = steadyNow();
  double window_start = t0_steady;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  while (elapsed() < o.seconds - 1e-3) {
    if (stop && stop->load()) {
      r.interrupted = true;
      break;
    }
    const double window = std::min(o.period, o.seconds - elapsed());
    const auto [truth, poses] = s.recordWithPoses(window);
    Sample x;
    x.t = elapsed();
    const double window_end = steadyNow();
    for (const Stall& st : stall_watch.stalls())
      if (st.end > window_start && st.end <= window_end) x.machine_stall = std::max(x.machine_stall, st.end - st.start);
    window_start = window_end;
    for (const Service& svc : services()) {
      ServiceProcess* p = s.service(svc.stack_name);
      if (p == nullptr) continue;
      x.pid[svc.stack_name] = p->pid();
      x.usage[svc.stack_name] = readProcUsage(p->pid());
    }
    double sum = 0;
    for (const auto& p : truth) {
      const double e = (p.p - r.goal).norm();
      sum += e;
      x.hover_max = std::max(x.hover_max, e);
    }
    x.truth_samples = truth.size();
    // The localization against ground truth: each pose against the truth sample nearest its frame stamp (both
    // CLOCK_REALTIME on this host; 220 Hz truth, so within 2.3 ms of the frame).
    x.poses = poses.size();
    double pose_sum = 0;
    size_t matched = 0, j = 0;
    for (const auto& p : poses) {
      while (j + 1 < truth.size() && truth[j + 1].stamp_ns <= p.stamp_ns) ++j;
      size_t k = j;
      if (j + 1 < truth.size() && truth[j + 1].stamp_ns - p.stamp_ns < p.stamp_ns - truth[j].stamp_ns) k = j + 1;
      if (truth.empty() || std::abs(truth[k].stamp_ns - p.stamp_ns) > 5000000) continue;
      const double e = (p.p - truth[k].p).norm();
      pose_sum += e;
      x.pose_err_max = std::max(x.pose_err_max, e);
      ++matched;
    }
    x.pose_err_mean = matched ? pose_sum / matched : 0;
    for (size_t i = 1; i < truth.size(); ++i)
      x.truth_max_gap = std::max(x.truth_max_gap, (truth[i].stamp_ns - truth[i - 1].stamp_ns) * 1e-9);
    x.hover_mean = truth.empty() ? 0 : sum / truth.size();
    {
      std::lock_guard<std::mutex> lock(watch.mutex);
      x.counters = watch.counters;
      x.counters_sent = watch.counters_sent;
      x.setpoints = watch.setpoints;
      x.seq_gaps = watch.gaps;
      x.seq_backwards = watch.backwards;
      x.setpoint_writers = watch.last_seq.size();
      x.setpoint_max_gap = watch.max_arrival_gap;
      watch.max_arrival_gap = 0;
    }
    csv.write(x);
    if (o.log) {
      std::fprintf(o.log,
                   "[soak] t %7.1f s%s hover mean %5.1f max %5.1f um, pose err max %5.1f um, setpoints %llu (gaps %llu), longest silence: "
                   "truth %.0f ms, setpoints %.0f ms, machine %.0f ms",
                   x.t, x.t <= o.warmup ? " (warm-up)" : "", x.hover_mean * 1e6, x.hover_max * 1e6, x.pose_err_max * 1e6,
                   static_cast<unsigned long long>(x.setpoints), static_cast<unsigned long long>(x.seq_gaps),
                   x.truth_max_gap * 1e3, x.setpoint_max_gap * 1e3, x.machine_stall * 1e3);
      for (const auto& [name, u] : x.usage)
        std::fprintf(o.log, " | %s rss %.0f kB fd %d thr %d shm %d/%.0f kB", name.c_str(), u.rss_kb, u.fds, u.threads,
                     u.shm_files, u.shm_kb);
      std::fprintf(o.log, "\n");
      std::fflush(o.log);
    }
    r.samples.push_back(std::move(x));
  }

  // Counters after the warm-up: the newest health against the one last seen before the warm-up ended.
  const Sample* base = nullptr;
  for (const Sample& x : r.samples)
    if (x.t <= o.warmup + 1e-9) base = &x;
  if (!r.samples.empty()) {
    for (const auto& [svc, cs] : r.samples.back().counters) {
      auto& d = r.counter_delta[svc];
      for (const auto& [c, v] : cs) {
        uint64_t before = 0;
        if (base) {
          const auto b = base->counters.find(svc);
          if (b != base->counters.end()) {
            const auto bc = b->second.find(c);
            if (bc != b->second.end()) before = bc->second;
          }
        }
        d[c] = v - before;
      }
    }
  }
  // The judged counters' movements after the warm-up, each excused if a machine stall ended shortly before it.
  const double judged_from = t0_steady + o.warmup;
  const std::vector<Stall> stalls = stall_watch.stalls();
  for (const Stall& st : stalls)
    if (st.end > judged_from) r.stalls.push_back(st);
  {
    std::lock_guard<std::mutex> lock(watch.mutex);
    for (CounterEvent e : watch.events) {
      if (e.t <= judged_from) continue;
      for (const Stall& st : stalls)
        e.excused = e.excused || (st.end <= e.t + 0.05 && st.end >= e.t - limits.attribution_window);
      e.t -= t0_steady;  // from here on: since the hold began, as the samples
      r.events.push_back(e);
    }
  }
  for (Stall& st : r.stalls) st.start -= t0_steady, st.end -= t0_steady;
  r.growth = growthOf(r.samples, o.warmup);
  r.checks = judge(r, limits, s);
  return r;
}

void printSummary(const Report& r, FILE* out) {
  const double span = r.samples.empty() ? 0 : r.samples.back().t;
  std::fprintf(out, "\n[soak] summary: %.0f s of closed-loop hover (%s), warm-up %.0f s, a sample every %.0f s, %zu samples\n",
               span, r.interrupted ? "interrupted" : "complete", r.options.warmup, r.options.period, r.samples.size());
  std::fprintf(out, "[soak] %-13s %-13s %12s %12s %8s %12s %12s %12s\n", "service", "resource", "first 1/3",
               "last 1/3", "growth", "first max", "last max", "slope /h");
  for (const Growth& g : r.growth)
    std::fprintf(out, "[soak] %-13s %-13s %12.1f %12.1f %7.2f%% %12.0f %12.0f %12.1f\n", g.service.c_str(),
                 g.resource.c_str(), g.first_mean, g.last_mean, g.pct, g.first_max, g.last_max, g.slope_per_h);
  std::fprintf(out, "[soak] health counters that moved after the warm-up:\n");
  for (const auto& [svc, cs] : r.counter_delta) {
    std::string line;
    for (const auto& [c, d] : cs)
      if (d > 0) line += " " + c + " +" + std::to_string(d);
    std::fprintf(out, "[soak]   %-14s%s\n", svc.c_str(), line.empty() ? " (none)" : line.c_str());
  }
  double worst = 0, mean = 0;
  size_t n = 0;
  for (const Sample& x : r.samples) {
    if (x.t <= r.options.warmup + 1e-9) continue;
    worst = std::max(worst, x.hover_max);
    mean += x.hover_mean;
    ++n;
  }
  std::fprintf(out, "[soak] hover after the warm-up: mean |p - goal| %.1f um over the windows, max %.1f um\n",
               n ? mean / n * 1e6 : 0.0, worst * 1e6);
  double longest = 0;
  for (const Stall& st : r.stalls) longest = std::max(longest, st.end - st.start);
  std::fprintf(out, "[soak] machine stalls >= 40 ms after the warm-up (a pinned %s thread per CPU): %zu, longest %.0f ms\n",
               r.stall_watch_realtime ? "SCHED_FIFO 90" : "(not real-time: FIFO refused)", r.stalls.size(), longest * 1e3);
  size_t excused = 0;
  for (const CounterEvent& e : r.events) excused += e.excused ? 1 : 0;
  std::fprintf(out, "[soak] judged counters that moved after the warm-up: %zu, of them %zu within %.1f s after a stall\n",
               r.events.size(), excused, r.attribution_window);
  for (const CounterEvent& e : r.events)
    std::fprintf(out, "[soak]   t %7.1f s %-14s %-40s +%llu%s\n", e.t, e.service.c_str(), e.counter.c_str(),
                 static_cast<unsigned long long>(e.delta), e.excused ? "  (after a machine stall)" : "");
  for (const Check& c : r.checks)
    std::fprintf(out, "[soak] %-4s %-48s %s\n", c.pass ? "ok" : "FAIL", c.name.c_str(), c.detail.c_str());
  std::fprintf(out, "[soak] %s\n", r.passed() ? "PASSED" : "FAILED");
  std::fflush(out);
}

}  // namespace rotamag::testing::soak
