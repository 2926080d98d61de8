#include "plant_dds.h"

#include <spdlog/spdlog.h>
#include <time.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <sstream>

#include "camera_publisher.h"
#include "rotamag/clock/clock.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"

namespace rotamag::plant {
namespace {

constexpr int64_t kErrorReportIntervalNs = 1'000'000'000;  // reportError at most once a second
constexpr std::size_t kMaxQueuedCommands = 512;  // per topic, waiting for model time to reach their stamps
constexpr double kResyncLag = 0.1;  // [s] behind the wall clock by more than this: drop the lag, count a resync

using rotamag::monotonicNs;

void sleepUntil(int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1'000'000'000;
  ts.tv_nsec = deadline_ns % 1'000'000'000;
  // EINTR (a signal): return, the loop checks shutdown::requested().
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

constexpr uint64_t kLoopSliceNs = 100'000;  // the shortest SCHED_OTHER slice Linux accepts (EEVDF, 6.12+)

// sched_setattr(2) (no glibc wrapper in Debian 12's glibc 2.36).
struct SchedAttr {
  uint32_t size;
  uint32_t sched_policy;
  uint64_t sched_flags;
  int32_t sched_nice;
  uint32_t sched_priority;
  uint64_t sched_runtime;
  uint64_t sched_deadline;
  uint64_t sched_period;
};

bool requestShortSlice(uint64_t slice_ns) {
  SchedAttr a{};
  a.size = sizeof(a);
  a.sched_policy = 0;  // SCHED_OTHER
  a.sched_nice = getpriority(PRIO_PROCESS, 0);  // keep the thread's nice value (0 = the calling thread)
  a.sched_runtime = slice_ns;
  return syscall(SYS_sched_setattr, 0, &a, 0) == 0;
}

using dds::toMsg;

}  // namespace

PlantDdsService::PlantDdsService(const PlantModel& model, dds::Node& node, CameraPublisher* cameras)
    : model_(model), node_(node), sim_(model), cameras_(cameras) {
  // Commands apply when model time reaches their stamps (the drive's time axis), paced or simulated: a streamed
  // schedule then plays where the drive computed it, also while the plant runs behind the wall clock.
  queued_.reserve(256);
  queued_magnet_.reserve(256);
  state_writer_ = node_.makeWriter<msg::CoilStatePubSubType>(dds::topic::kCoilState, "stream");
  truth_writer_ = node_.makeWriter<msg::DeviceStatePubSubType>(dds::topic::kGroundTruth, "stream");
  command_reader_ = node_.makeReader<msg::CoilCommandPubSubType>(
      dds::topic::kCoilCommand, "stream",
      [this](const msg::CoilCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
        if (command_seq_.fresh(info, c.header().seq())) onCommand(c);  // duplicates and replays change nothing
      });
  state_msg_.header().frame_id("world");
  truth_msg_.header().frame_id("world");
  if (sim_.hasCommandedMagnet()) {
    // The actuator magnet follows the actuator-motor drive's commands (docs/plant.md "Magnet").
    magnet_writer_ = node_.makeWriter<msg::MagnetStatePubSubType>(dds::topic::kMagnetState, "stream");
    magnet_reader_ = node_.makeReader<msg::MagnetCommandPubSubType>(
        dds::topic::kMagnetCommand, "stream",
        [this](const msg::MagnetCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
          if (magnet_seq_.fresh(info, c.header().seq())) onMagnetCommand(c);  // duplicates and replays: nothing
        });
    magnet_msg_.header().frame_id("world");
    const double step = model_.config().integration.step;
    magnet_publish_every_ =
        std::max(1, static_cast<int>(std::lround(1.0 / (step * model_.config().publish.magnet_state_rate))));
  }
}

PlantDdsService::~PlantDdsService() {
  command_reader_.reset();  // no callback into queued_ / mutex_ (declared after the reader) while they go away
  magnet_reader_.reset();
}

namespace {

std::string validatePose(const msg::Vector3& p, const msg::Quaternion& q, double angle, double rate) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) return "non-finite position";
  if (!std::isfinite(q.w()) || !std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z()))
    return "non-finite orientation";
  const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (std::abs(n - 1.0) > 1e-3) {
    std::ostringstream why;
    why << "orientation is not a unit quaternion (|q| = " << n << ")";
    return why.str();
  }
  if (!std::isfinite(angle) || !std::isfinite(rate)) return "non-finite spin angle or rate";
  return {};
}

}  // namespace

std::string PlantDdsService::validateMagnetCommand(const msg::MagnetCommand& c) {
  std::string why = validatePose(c.position(), c.orientation(), c.spin_angle(), c.spin_rate());
  if (!why.empty() || c.schedule().empty()) return why;
  if (!(std::isfinite(c.schedule_period()) && c.schedule_period() > 0 && c.schedule_period() <= 0.1))
    return "schedule_period " + std::to_string(c.schedule_period()) + " s not in (0, 0.1]";
  const auto& sp = c.safe_position();
  if (!(std::isfinite(c.safe_speed()) && c.safe_speed() > 0) || !std::isfinite(sp.x()) || !std::isfinite(sp.y()) ||
      !std::isfinite(sp.z()))
    return "safe_position must be finite and safe_speed finite and > 0";
  for (std::size_t j = 0; j < c.schedule().size(); ++j) {
    const msg::MagnetSample& m = c.schedule()[j];
    why = validatePose(m.position(), m.orientation(), m.spin_angle(), m.spin_rate());
    const auto& v = m.velocity();
    const auto& dq = m.orientation_rate();
    if (why.empty() && !(std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()) &&
                         std::isfinite(dq.w()) && std::isfinite(dq.x()) && std::isfinite(dq.y()) &&
                         std::isfinite(dq.z())))
      why = "non-finite velocity or orientation rate";
    if (!why.empty()) return "schedule[" + std::to_string(j) + "]: " + why;
  }
  return {};
}

void PlantDdsService::rejected(const char* what, uint64_t seq, const std::string& why) {
  bool report = false;
  uint64_t suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t now = dds::nowNs();
    if (now - last_error_report_ns_ >= kErrorReportIntervalNs) {
      report = true;
      suppressed = suppressed_errors_;
      suppressed_errors_ = 0;
      last_error_report_ns_ = now;
    } else {
      ++suppressed_errors_;
    }
  }
  if (report) {
    std::string text = std::string("rejected ") + what + " seq " + std::to_string(seq) + ": " + why;
    if (suppressed > 0) text += " (+" + std::to_string(suppressed) + " more rejected since the last report)";
    node_.reportError(text);
  }
}

void PlantDdsService::onMagnetCommand(const msg::MagnetCommand& c) {
  const std::string why = validateMagnetCommand(c);
  if (!why.empty()) {
    node_.count("magnet_commands_rejected");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      magnet_rejected_ = true;
    }
    rejected("magnet command", c.header().seq(), why);
    return;
  }
  PendingMagnet m;
  m.position = Vec3(c.position().x(), c.position().y(), c.position().z());
  m.orientation = Quat(c.orientation().w(), c.orientation().x(), c.orientation().y(), c.orientation().z());
  m.spin_angle = c.spin_angle();
  m.spin_rate = c.spin_rate();
  m.enabled = c.enabled();
  if (!c.schedule().empty()) {
    // Streamed command (docs/drive.md "Streamed output"): the arm and motor play it until the next one replaces it.
    auto s = std::make_shared<drive::OutputSchedule>();
    s->period = c.schedule_period();
    s->count = static_cast<int>(std::min<std::size_t>(c.schedule().size(), drive::kMaxScheduleSamples));
    for (int j = 0; j < s->count; ++j) {
      const msg::MagnetSample& in = c.schedule()[j];
      drive::OutputFrame& f = s->samples[j];
      f.count = 8;
      const double v[8] = {in.position().x(), in.position().y(), in.position().z(), in.orientation().w(),
                           in.orientation().x(), in.orientation().y(), in.orientation().z(), in.spin_angle()};
      const double r[8] = {in.velocity().x(), in.velocity().y(), in.velocity().z(), in.orientation_rate().w(),
                           in.orientation_rate().x(), in.orientation_rate().y(), in.orientation_rate().z(),
                           in.spin_rate()};
      for (int i = 0; i < 8; ++i) {
        f.value[i] = v[i];
        f.rate[i] = r[i];
      }
    }
    m.schedule = std::move(s);
    m.safe_position = Vec3(c.safe_position().x(), c.safe_position().y(), c.safe_position().z());
    m.safe_speed = c.safe_speed();
  }
  m.stamp_ns = c.header().stamp_ns();
  std::lock_guard<std::mutex> lock(mutex_);
  if (queued_magnet_.size() >= kMaxQueuedCommands) queued_magnet_.erase(queued_magnet_.begin());
  queued_magnet_.emplace_back(c.header().stamp_ns(), std::move(m));  // applied at its own model instant
}

void PlantDdsService::applyMagnet(const PendingMagnet& m) {
  if (m.schedule)
    sim_.setMagnetSchedule(*m.schedule, m.safe_position, m.safe_speed, m.enabled, clock_.modelTime(m.stamp_ns));
  else
    sim_.setMagnetCommand(m.position, m.orientation, m.spin_angle, m.spin_rate, m.enabled);
  node_.count("magnet_commands_applied");
}

namespace {

std::string validateCurrents(const PlantModel& model, const double* current, const double* rate, const char* what) {
  std::ostringstream why;
  for (int ch = 0; ch < PlantModel::kChannels; ++ch) {
    const double i = current[ch];
    const double r = rate[ch];
    const AmplifierChannel& a = model.amplifier(ch);
    if (!std::isfinite(i) || !std::isfinite(r)) {
      why << what << "channel " << ch << ": non-finite current or rate";
      return why.str();
    }
    if (std::abs(i) > a.peak_current) {
      why << what << "channel " << ch << ": current " << i << " A beyond the peak rating " << a.peak_current << " A";
      return why.str();
    }
    const double max_rate = 10.0 * a.supply_voltage / a.inductance;
    if (std::abs(r) > max_rate) {
      why << what << "channel " << ch << ": current rate " << r << " A/s beyond 10 V_supply/L = " << max_rate
          << " A/s";
      return why.str();
    }
  }
  return {};
}

}  // namespace

std::string PlantDdsService::validateCommand(const PlantModel& model, const msg::CoilCommand& c) {
  std::string why = validateCurrents(model, c.current().data(), c.current_rate().data(), "");
  if (!why.empty() || c.schedule().empty()) return why;
  std::ostringstream w;
  if (!(std::isfinite(c.schedule_period()) && c.schedule_period() > 0 && c.schedule_period() <= 0.1)) {
    w << "schedule_period " << c.schedule_period() << " s not in (0, 0.1]";
    return w.str();
  }
  if (!(std::isfinite(c.safe_ramp_time()) && c.safe_ramp_time() > 0 && c.safe_ramp_time() <= 1.0)) {
    w << "safe_ramp_time " << c.safe_ramp_time() << " s not in (0, 1]";
    return w.str();
  }
  for (std::size_t j = 0; j < c.schedule().size(); ++j) {
    const msg::CoilSample& smp = c.schedule()[j];
    why = validateCurrents(model, smp.current().data(), smp.current_rate().data(),
                           ("schedule[" + std::to_string(j) + "] ").c_str());
    if (!why.empty()) return why;
  }
  return {};
}

void PlantDdsService::onCommand(const msg::CoilCommand& c) {
  const std::string why = validateCommand(model_, c);
  if (!why.empty()) {
    node_.count("commands_rejected");
    rejected("coil command", c.header().seq(), why);
    return;
  }
  PendingCommand p;
  for (int ch = 0; ch < PlantModel::kChannels; ++ch) {
    p.current[ch] = c.current()[ch];
    p.rate[ch] = c.current_rate()[ch];
  }
  p.enabled = c.enabled();
  if (!c.schedule().empty()) {
    // Streamed command (docs/drive.md "Streamed output"): the amplifiers play it until the next one replaces it.
    auto s = std::make_shared<drive::OutputSchedule>();
    s->period = c.schedule_period();
    s->count = static_cast<int>(std::min<std::size_t>(c.schedule().size(), drive::kMaxScheduleSamples));
    for (int j = 0; j < s->count; ++j) {
      drive::OutputFrame& f = s->samples[j];
      f.count = PlantModel::kChannels;
      for (int ch = 0; ch < PlantModel::kChannels; ++ch) {
        f.value[ch] = c.schedule()[j].current()[ch];
        f.rate[ch] = c.schedule()[j].current_rate()[ch];
      }
    }
    p.schedule = std::move(s);
    p.safe_ramp_time = c.safe_ramp_time();
  }
  p.stamp_ns = c.header().stamp_ns();
  std::lock_guard<std::mutex> lock(mutex_);
  // Bounded: commands stamped far ahead of model time (a drive on another clock) must not pile up.
  if (queued_.size() >= kMaxQueuedCommands) queued_.erase(queued_.begin());
  queued_.emplace_back(c.header().stamp_ns(), std::move(p));  // applied at its own model instant
}

void PlantDdsService::applyCommand(const PendingCommand& p) {
  // A schedule plays on the drive's time axis: sample 0 at the model instant of its stamp (commands are applied once
  // model time reaches their stamps, so that instant is at most one step back). A plain command applies from the
  // present model time: i_ref = current + rate (t - t_now) for <= 5 ms.
  if (p.schedule)
    sim_.setCommandSchedule(*p.schedule, p.safe_ramp_time, p.enabled, clock_.modelTime(p.stamp_ns));
  else
    sim_.setCommand(p.current, p.rate, p.enabled);
  node_.count("commands_applied");
}

void PlantDdsService::applyQueued(int64_t stamp_ns) {
  std::optional<PendingCommand> p;
  std::optional<PendingMagnet> m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t used = 0;
    for (std::size_t i = 0; i < queued_.size(); ++i)
      if (queued_[i].first <= stamp_ns) {
        p = queued_[i].second;  // arrival order = stamp order from one drive; the latest due wins
        used = i + 1;
      }
    queued_.erase(queued_.begin(), queued_.begin() + static_cast<std::ptrdiff_t>(used));
    used = 0;
    for (std::size_t i = 0; i < queued_magnet_.size(); ++i)
      if (queued_magnet_[i].first <= stamp_ns) {
        m = queued_magnet_[i].second;  // the same for the motor drive's commands
        used = i + 1;
      }
    queued_magnet_.erase(queued_magnet_.begin(), queued_magnet_.begin() + static_cast<std::ptrdiff_t>(used));
  }
  if (m) applyMagnet(*m);
  if (p) applyCommand(*p);
}

void PlantDdsService::publish() {
  const double t = sim_.time();
  const Vec3 i = sim_.currents();
  const Vec3 v = sim_.voltages();
  state_msg_.header().stamp_ns(clock_.stampNs(t));
  state_msg_.sim_time(t);
  for (int ch = 0; ch < PlantModel::kChannels; ++ch) {
    state_msg_.current()[ch] = i[ch];
    state_msg_.voltage()[ch] = v[ch];
  }
  toMsg(sim_.fieldAtCenter(), state_msg_.field_at_center());
  state_msg_.fault_flags(sim_.takeFaultFlags());
  state_writer_->write(state_msg_);
  publishTruth();
}

void PlantDdsService::publishTruth() {
  const double t = sim_.time();
  const int64_t stamp = clock_.stampNs(t);
  for (int k = 0; k < model_.deviceCount(); ++k) {
    const DeviceSnapshot d = sim_.device(k);
    truth_msg_.header().stamp_ns(stamp);
    truth_msg_.sim_time(t);
    truth_msg_.device_id(model_.device(k).deviceId());
    toMsg(d.position, truth_msg_.position());
    truth_msg_.orientation().w(d.orientation.w());
    truth_msg_.orientation().x(d.orientation.x());
    truth_msg_.orientation().y(d.orientation.y());
    truth_msg_.orientation().z(d.orientation.z());
    toMsg(d.outputs.velocity, truth_msg_.velocity());
    toMsg(d.outputs.angular_velocity, truth_msg_.angular_velocity());
    toMsg(d.outputs.magnetic_torque, truth_msg_.magnetic_torque());
    toMsg(d.outputs.magnetic_force, truth_msg_.magnetic_force());
    truth_writer_->write(truth_msg_);
  }
}

void PlantDdsService::publishMagnet() {
  if (!magnet_writer_) return;
  const double t = sim_.time();
  const MagnetSnapshot m = sim_.magnet();
  uint32_t flags = magnet_flags_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (magnet_rejected_) flags |= kMagnetCommandRejected;
    magnet_rejected_ = false;
  }
  if (!sim_.magnetInput().enabled) flags |= kMagnetDisabled;
  if (m.stale) flags |= kMagnetCommandStale;
  magnet_flags_ = 0;
  magnet_msg_.header().stamp_ns(clock_.stampNs(t));
  toMsg(m.state.position, magnet_msg_.position());
  magnet_msg_.orientation().w(m.state.orientation.w());
  magnet_msg_.orientation().x(m.state.orientation.x());
  magnet_msg_.orientation().y(m.state.orientation.y());
  magnet_msg_.orientation().z(m.state.orientation.z());
  magnet_msg_.spin_angle(m.state.spin_angle);
  magnet_msg_.spin_rate(m.spin_rate);
  toMsg(sim_.magnetMoment(), magnet_msg_.dipole_moment());
  magnet_msg_.fault_flags(flags);
  magnet_writer_->write(magnet_msg_);
}

void PlantDdsService::reportIntegratorFailures() {
  const long total = sim_.integratorFailures();
  if (total != integrator_failures_seen_) {
    node_.count("integrator_failures", static_cast<uint64_t>(total - integrator_failures_seen_));
    integrator_failures_seen_ = total;
    const std::vector<IntegratorFailure> failures = sim_.takeIntegratorFailures();
    bool report = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);  // the commands' error rate limiter: at most one report a second
      const int64_t now = dds::nowNs();
      if (now - last_error_report_ns_ >= kErrorReportIntervalNs) {
        report = true;
        last_error_report_ns_ = now;
      }
    }
    if (report && !failures.empty())
      node_.reportError("plant integrator failure " + std::to_string(total) + ": " + failures.back().message);
    if (degraded_until_ < sim_.time()) node_.setState(dds::HealthState::kDegraded);
    degraded_until_ = sim_.time() + 1.0;
  } else if (degraded_until_ >= 0.0 && sim_.time() > degraded_until_) {
    degraded_until_ = -1.0;
    node_.setState(dds::HealthState::kOk);
  }
}

void PlantDdsService::stepAndPublish(long tick, int publish_every, bool await_cameras) {
  sim_.step();
  reportIntegratorFailures();
  if (magnet_writer_) {
    if (sim_.magnet().stale) magnet_flags_ |= kMagnetCommandStale;  // between samples too
    if (!sim_.magnetInput().enabled) magnet_flags_ |= kMagnetDisabled;
    if (tick % magnet_publish_every_ == 0) publishMagnet();
  }
  const bool frame_instant = cameras_ != nullptr && cameras_->onStep(tick, sim_, clock_.stampNs(sim_.time()));
  if (frame_instant && await_cameras) cameras_->waitIdle();
  if (tick % publish_every == 0) {
    publish();
  } else if (frame_instant) {
    publishTruth();  // so every frame has a ground-truth sample of the same instant and stamp
  }
}

int PlantDdsService::failed(const std::exception& e) {
  node_.setState(dds::HealthState::kError);
  node_.reportError(std::string("plant model failed: ") + e.what());
  return 1;
}

int PlantDdsService::run(const PlantRunOptions& options) {
  if (node_.lockstep()) return runLockstep(options);
  const double step = model_.config().integration.step;
  const int64_t step_ns = static_cast<int64_t>(std::llround(step * 1e9));
  const int publish_every =
      std::max(1, static_cast<int>(std::lround(1.0 / (step * model_.config().publish.state_rate))));
  spdlog::info("plant: step {} ms, publishing coil state and ground truth every {} steps ({:.0f} Hz), {}", step * 1e3,
               publish_every, 1.0 / (step * publish_every),
               options.realtime ? "paced to the wall clock" : "unpaced (as fast as possible)");
  if (options.duration > 0) spdlog::info("plant: running for {} s of model time", options.duration);

  // A short EEVDF slice lets the loop preempt on wakeup whatever runs on its core (the camera thread, other
  // processes); measured on the 2-core VM under load: 3-4x fewer overruns (docs/plant.md "Cameras").
  if (options.realtime && !requestShortSlice(kLoopSliceNs))
    spdlog::info("plant: kernel refused a {} us scheduling slice for the integration loop (pre-6.12 kernel?); "
                 "pacing uses the default slice", kLoopSliceNs / 1000);
  node_.setState(dds::HealthState::kOk);
  int64_t deadline = monotonicNs();
  const int64_t wall_start = deadline;
  clock_.start(rotamag::wallNs(), sim_.time());
  publish();  // the initial state, so late joiners see the plant at once
  publishMagnet();
  if (cameras_) cameras_->onStep(0, sim_, clock_.stampNs(sim_.time()));  // frame 0: the initial state
  long tick = 0;
  uint64_t overruns = 0;
  int exit_code = 0;
  try {
    while (!dds::shutdown::requested()) {
      if (options.duration > 0 && sim_.time() >= options.duration - 0.5 * step) break;
      applyQueued(clock_.stampNs(sim_.time() + 0.5 * step));  // every command stamped up to this step's start
      stepAndPublish(++tick, publish_every, false);
      if (!options.realtime) continue;
      deadline += step_ns;
      const int64_t now = monotonicNs();
      if (now <= deadline) {
        sleepUntil(deadline);
      } else {
        // Behind: no sleep, the next steps run back to back until model time catches up with the wall clock.
        ++overruns;
        node_.count("overruns");
        if (now - deadline > static_cast<int64_t>(kResyncLag * 1e9)) {
          node_.count("resyncs");
          spdlog::warn("plant: {:.0f} ms behind the wall clock at t = {:.3f} s; dropping the lag",
                       (now - deadline) * 1e-6, sim_.time());
          clock_.slip(now - deadline);  // later outputs are stamped when they are actually due
          deadline = now;
        }
      }
    }
  } catch (const std::exception& e) {
    exit_code = failed(e);
  }
  publish();
  publishMagnet();
  const double wall = (monotonicNs() - wall_start) * 1e-9;
  const SimulatorStats& st = sim_.stats();
  spdlog::info("plant: stopped at t = {:.3f} s after {:.3f} s wall ({:.1f}x real time), {} overruns, "
               "{} CVODE steps, {} RHS evaluations, {} restarts", sim_.time(), wall,
               wall > 0 ? sim_.time() / wall : 0.0, overruns, st.cvode_steps, st.rhs_evaluations, st.reinits);
  if (cameras_)
    spdlog::info("plant: {} camera frames published, {} dropped (camera thread busy)", cameras_->framesPublished(),
                 cameras_->framesDropped());
  if (exit_code == 0) node_.setState(dds::HealthState::kStopping);
  return exit_code;
}

int PlantDdsService::runLockstep(const PlantRunOptions& options) {
  const double step = model_.config().integration.step;
  const int publish_every =
      std::max(1, static_cast<int>(std::lround(1.0 / (step * model_.config().publish.state_rate))));
  std::string wait;
  for (const auto& n : options.lockstep_wait) wait += (wait.empty() ? "" : ", ") + n;
  const int quantum = std::max(1, static_cast<int>(std::lround(options.lockstep_quantum / step)));
  spdlog::info("plant: simulated clock (lock-step, a tick every {} ms = {} steps); waiting for [{}] before the first "
               "step", quantum * step * 1e3, quantum, wait);
  dds::SimClockMaster master(node_, dds::SimClockMaster::Options{options.lockstep_wait, options.lockstep_hold,
                                                                 options.lockstep_drop_after});
  node_.setState(dds::HealthState::kOk);
  clock_.start(rotamag::wallNs(), sim_.time());  // the stamp axis: model time 0 at the wall time of the start
  publish();
  publishMagnet();
  if (cameras_) {
    cameras_->onStep(0, sim_, clock_.stampNs(sim_.time()));
    cameras_->waitIdle();
  }
  const int64_t wall_start = monotonicNs();
  long tick = 0;
  int exit_code = 0;
  bool started = false;
  try {
    // Tick: model time t is reached and all of its outputs are written; the participants act at t and answer.
    // The grant: participants act at every instant up to the last step start of this quantum.
    while (master.advance(clock_.stampNs(sim_.time()), clock_.stampNs(sim_.time() + (quantum - 1) * step))) {
      if (!started) {
        started = true;
        spdlog::info("plant: lock-step participants: {}", [&] {
          std::string s;
          for (const auto& n : master.participants()) s += (s.empty() ? "" : ", ") + n;
          return s;
        }());
      }
      if (dds::shutdown::requested()) break;
      if (options.duration > 0 && sim_.time() >= options.duration - 0.5 * step) break;
      for (int k = 0; k < quantum; ++k) {
        // The command in force from this step's start (half a step of slack for the stamps' rounding).
        applyQueued(clock_.stampNs(sim_.time() + 0.5 * step));
        stepAndPublish(++tick, publish_every, true);  // every frame of an instant is written before the tick
      }
    }
  } catch (const std::exception& e) {
    exit_code = failed(e);
  }
  publish();
  publishMagnet();
  const double wall = (monotonicNs() - wall_start) * 1e-9;
  const SimulatorStats& st = sim_.stats();
  spdlog::info("plant: stopped at t = {:.3f} s after {:.3f} s wall ({:.2f} simulated s per wall s), {} ticks, "
               "{:.1f} s stalled; {} CVODE steps, {} RHS evaluations", sim_.time(), wall,
               wall > 0 ? sim_.time() / wall : 0.0, master.ticks(), master.stalledSeconds(), st.cvode_steps,
               st.rhs_evaluations);
  if (cameras_)
    spdlog::info("plant: {} camera frames published, {} dropped", cameras_->framesPublished(),
                 cameras_->framesDropped());
  if (exit_code == 0) node_.setState(dds::HealthState::kStopping);
  return exit_code;
}

}  // namespace rotamag::plant
