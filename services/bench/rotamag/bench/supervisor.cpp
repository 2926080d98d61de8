#include "rotamag/bench/supervisor.h"

#include <signal.h>
#include <string.h>

#include <sstream>
#include <thread>

namespace rotamag::bench {

namespace {
std::chrono::milliseconds ms(double seconds) { return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000.0)); }
}  // namespace

Supervisor::Supervisor(ComposeFile compose, OutputSink& sink, SupervisorOptions options)
    : compose_(std::move(compose)), sink_(sink), options_(std::move(options)), order_(startOrder(compose_)) {}

Supervisor::~Supervisor() { stopAll(); }

void Supervisor::note(const std::string& text) const {
  if (options_.note) options_.note(text);
}

const ChildProcess* Supervisor::child(const std::string& name) const {
  for (const auto& [n, c] : started_) {
    if (n == name) return c.get();
  }
  return nullptr;
}

bool Supervisor::waitReady(const ServiceSpec& s, ChildProcess& c, RunResult& result) {
  auto died = [&]() {
    if (s.job) return false;  // a job that is already done is not a failure to start
    if (auto st = c.poll()) {
      result.status[s.name] = *st;
      result.exit_code = 1;
      result.reason = "service '" + s.name + "' (pid " + std::to_string(c.pid()) + ") " + describeStatus(*st) +
                      " before it was ready";
      return true;
    }
    return false;
  };
  auto interrupted = [&]() {
    const int sig = options_.stop_signal ? options_.stop_signal() : 0;
    if (sig == 0) return false;
    result.exit_code = 128 + sig;
    result.reason = std::string("interrupted by ") + strsignal(sig) + " while starting '" + s.name + "'";
    return true;
  };

  if (s.ready.topic_health) {
    if (!options_.probe) {
      result.exit_code = 1;
      result.reason = "service '" + s.name + "' asks for ready.topic_health but the launcher has no health probe";
      return false;
    }
    const std::string health_name = s.ready.health_name.empty() ? s.name : s.ready.health_name;
    const auto deadline = std::chrono::steady_clock::now() + ms(s.ready.timeout);
    while (!options_.probe->healthSeen(health_name, c.pid())) {
      if (died() || interrupted()) return false;
      if (std::chrono::steady_clock::now() >= deadline) {
        std::ostringstream m;
        m << "service '" << s.name << "' (pid " << c.pid() << ") published no health sample on rotamag/health within "
          << s.ready.timeout << " s (is it on domain " << (options_.environment.count("ROTAMAG_DOMAIN_ID") ? options_.environment.at("ROTAMAG_DOMAIN_ID") : "?")
          << "? raise ready.timeout if it starts slowly)";
        result.exit_code = 1;
        result.reason = m.str();
        return false;
      }
      std::this_thread::sleep_for(options_.poll_period);
    }
  }
  const auto until = std::chrono::steady_clock::now() + ms(s.ready.delay);
  while (std::chrono::steady_clock::now() < until) {
    if (died() || interrupted()) return false;
    std::this_thread::sleep_for(std::min(options_.poll_period, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                                   until - std::chrono::steady_clock::now()) +
                                                                   std::chrono::milliseconds(1)));
  }
  return !died();
}

bool Supervisor::startAll(RunResult& result) {
  for (const auto& name : order_) {
    const ServiceSpec& s = *compose_.find(name);
    ChildSpec spec;
    spec.name = s.name;
    spec.argv = s.command;
    spec.environment = options_.environment;
    for (const auto& [k, v] : s.environment) spec.environment[k] = v;
    std::unique_ptr<ChildProcess> c;
    try {
      c = std::make_unique<ChildProcess>(spec, sink_);
    } catch (const SpawnError& e) {
      if (s.optional) {  // e.g. an executable this build does not have: the run goes on without it
        note(std::string("optional service cannot start: ") + e.what() + "; continuing without it");
        optional_failed_.insert(s.name);
        continue;
      }
      result.exit_code = 1;
      result.reason = std::string("cannot start service ") + e.what();
      return false;
    }
    note("started " + s.name + " (pid " + std::to_string(c->pid()) + "): " + s.command.front());
    ChildProcess& ref = *c;
    started_.emplace_back(s.name, std::move(c));
    if (s.optional) {
      RunResult r;
      if (!waitReady(s, ref, r)) {
        if (r.exit_code > 128) {  // interrupted
          result = r;
          return false;
        }
        note("optional " + r.reason + "; continuing without it");
        optional_failed_.insert(s.name);
        continue;
      }
    } else if (!waitReady(s, ref, result)) {
      return false;
    }
    if (s.ready.topic_health || s.ready.delay > 0) note(s.name + " is ready");
  }
  return true;
}

RunResult Supervisor::watch() {
  RunResult result;
  bool have_job = false;
  for (const auto& s : compose_.services) have_job = have_job || s.job;
  for (;;) {
    if (const int sig = options_.stop_signal ? options_.stop_signal() : 0) {
      result.exit_code = 128 + sig;
      result.reason = std::string("interrupted by ") + strsignal(sig);
      return result;
    }
    bool jobs_running = false;
    int job_code = 0;
    for (auto& [name, c] : started_) {
      const ServiceSpec& s = *compose_.find(name);
      const auto st = c->poll();
      if (st) result.status[name] = *st;
      if (s.job) {
        if (!st) {
          jobs_running = true;
        } else if (job_code == 0) {
          job_code = exitCodeOf(*st);
        }
      } else if (st && s.optional) {
        if (optional_failed_.insert(name).second) {
          note("optional service '" + name + "' (pid " + std::to_string(c->pid()) + ") " + describeStatus(*st) + "; the run goes on");
        }
      } else if (st) {
        result.exit_code = 1;
        result.reason = "service '" + name + "' (pid " + std::to_string(c->pid()) + ") " + describeStatus(*st) +
                        " while the bench was running";
        return result;
      }
    }
    if (have_job && !jobs_running) {
      result.exit_code = job_code;
      result.reason = job_code == 0 ? "the job finished" : "the job failed (exit code " + std::to_string(job_code) + ")";
      return result;
    }
    std::this_thread::sleep_for(options_.poll_period);
  }
}

void Supervisor::stopAll() {
  for (auto it = started_.rbegin(); it != started_.rend(); ++it) {
    auto& [name, c] = *it;
    const bool was_running = !c->exited() && !c->poll();
    const double grace = compose_.find(name)->stop_timeout;
    const int st = c->stop(ms(grace));
    last_status_[name] = st;
    if (was_running) {
      note("stopped " + name + " (pid " + std::to_string(c->pid()) + "): " + describeStatus(st) +
           (c->neededKill() ? " — it ignored SIGTERM for " + std::to_string(grace).substr(0, 4) + " s, process group killed" : ""));
    }
  }
  started_.clear();
}

RunResult Supervisor::run() {
  RunResult start;
  RunResult result = startAll(start) ? watch() : start;
  stopAll();
  for (const auto& [name, st] : last_status_) result.status.emplace(name, st);  // keeps statuses seen earlier
  return result;
}

}  // namespace rotamag::bench
