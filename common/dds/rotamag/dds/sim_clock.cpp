#include "rotamag/dds/sim_clock.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>

#include "rotamag/msg/clockPubSubTypes.h"

namespace rotamag::dds {
namespace {

constexpr auto kGiveUpOnSamples = std::chrono::milliseconds(250);  // wall, without progress: re-base a reader
constexpr int64_t kNoTickWhileStopping = 500'000'000;              // wall: the plant is gone, stop waiting
constexpr int64_t kResendPeriod = 100'000'000;                     // wall: a tick is re-sent while awaited
constexpr int64_t kStallReport = 1'000'000'000;                    // wall

uint64_t randomIncarnation() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(monotonicNs());
}

lockstep::Counts fromMsg(const std::vector<msg::TopicCount>& v) {
  lockstep::Counts c;
  for (const auto& t : v) c[t.topic().to_string()] = t.count();
  return c;
}

void toMsg(const lockstep::Counts& c, std::vector<msg::TopicCount>& v) {
  v.clear();
  for (const auto& [topic, n] : c) {
    if (v.size() == 48) {
      spdlog::error("lock-step: more than 48 counted topics; '{}' and later ones are not gated", topic);
      break;
    }
    msg::TopicCount t;
    t.topic(topic);
    t.count(n);
    v.push_back(t);
  }
}

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

// ---------------------------------------------------------------- SimClock (participant / follower)

SimClock::SimClock(Node& node) : node_(node), incarnation_(randomIncarnation()) {
  ack_msg_.participant(node_.serviceName());
  ack_msg_.incarnation(incarnation_);
  ack_writer_ = node_.makeWriter<msg::SimAckPubSubType>(topic::kClockAck, "clock");
  thread_ = std::thread([this] { loop(); });
  tick_reader_ = node_.makeReader<msg::SimTickPubSubType>(
      topic::kClockTick, "clock", [this](const msg::SimTick& t, const auto&) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          // The master waits for us before it publishes the next tick, so at most one new tick is pending;
          // a re-sent tick replaces itself.
          if (!pending_ || t.tick() >= pending_tick_.tick()) {
            pending_tick_ = t;
            pending_wall_ns_ = wallNs();
          }
          pending_ = true;
        }
        cv_.notify_all();
      });
}

SimClock::~SimClock() {
  leave();
  tick_reader_.reset();
  stop_.store(true);
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (&processClock() == this) setProcessClock(nullptr);
}

void SimClock::join() {
  uint64_t tick = 0;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (joined_) return;
    // Model time starts with the plant's first tick; before it this process has no present time to act in.
    int64_t waited_since = wallNs();
    while (tick_ == 0 && !stop_.load() && !shutdown::requested()) {
      cv_.wait_for(lock, std::chrono::milliseconds(50));
      if (wallNs() - waited_since > 5'000'000'000) {
        spdlog::info("[{}] lock-step: waiting for the simulated clock (is rotamag-plant-sim running with "
                     "ROTAMAG_CLOCK=sim on this domain?)", node_.serviceName());
        waited_since = wallNs();
      }
    }
    if (tick_ == 0) return;
    joined_ = true;
    // The joining thread holds the present tick until its first sleepUntil: the model does not move on while it
    // sets up (a test sends its first command at a known model instant).
    busy_ = true;
    tick = acked_ = tick_ - 1;
  }
  spdlog::info("[{}] lock-step: joining the simulated clock", node_.serviceName());
  node_.deferDelivery(true);
  sendAck(tick, false);
}

void SimClock::leave() {
  uint64_t tick = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!joined_) return;
    joined_ = false;
    tick = tick_;
    release_ = true;  // an activity still asleep returns
  }
  cv_.notify_all();
  node_.deferDelivery(false);
  sendAck(tick, true);
}

bool SimClock::joined() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return joined_;
}

bool SimClock::waitStarted(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return tick_ > 0; });
}

int64_t SimClock::nowNs() {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_ns_;
}

void SimClock::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_pending_ = true;
  }
  cv_.notify_all();
}

void SimClock::sendAck(uint64_t tick, bool leaving) {
  std::lock_guard<std::mutex> lock(ack_mutex_);
  const int64_t t0 = wallNs();
  ack_msg_.tick(tick);
  ack_msg_.leaving(leaving);
  toMsg(node_.writtenCounts(), ack_msg_.written());
  ack_msg_.header().stamp_ns(0);
  ack_writer_->write(ack_msg_);
  if (wallNs() - t0 > 100'000'000)
    spdlog::warn("[{}] lock-step: answering tick {} took {:.0f} ms", node_.serviceName(), tick, (wallNs() - t0) * 1e-6);
}

bool SimClock::sleepUntil(int64_t deadline_ns) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto stopping = [this] {
    return shutdown::requested() && wallNs() - last_tick_wall_ns_ > kNoTickWhileStopping;
  };
  if (!joined_) {  // follower: model time as published
    while (tick_time_ns_ < deadline_ns && !wake_pending_ && !stopping())
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    wake_pending_ = false;
    return tick_time_ns_ >= deadline_ns;
  }
  if (busy_ && deadline_ns <= grant_ns_) {  // more work due within the tick this activity holds
    now_ns_ = std::max(now_ns_, deadline_ns);
    return true;
  }
  uint64_t ack = 0;
  if (busy_ && busy_since_ns_ != 0 && wallNs() - busy_since_ns_ > 500'000'000)
    spdlog::info("[{}] lock-step: the activity held tick {} for {:.0f} ms of wall time", node_.serviceName(), tick_,
                 (wallNs() - busy_since_ns_) * 1e-6);
  if (busy_) {
    busy_ = false;
    if (tick_ > acked_) ack = acked_ = tick_;
  }
  sleeping_ = true;
  deadline_ns_ = deadline_ns;
  release_ = false;
  if (ack != 0) {
    lock.unlock();
    sendAck(ack, false);
    lock.lock();
  }
  while (!release_ && !stop_.load() && !stopping()) cv_.wait_for(lock, std::chrono::milliseconds(50));
  sleeping_ = false;
  if (!release_ || !joined_) {
    busy_ = false;
    return false;
  }
  release_ = false;
  return now_ns_ >= deadline_ns;
}

void SimClock::loop() {
  for (;;) {
    msg::SimTick t;
    int64_t received_wall = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(100), [this] { return pending_ || stop_.load(); });
      if (stop_.load()) return;
      if (!pending_) continue;
      t = pending_tick_;
      received_wall = pending_wall_ns_;
      pending_ = false;
      if (t.tick() <= tick_) {
        // A re-sent tick: answer again if this one is done (the first answer may not have reached the master).
        const bool done = joined_ && !busy_ && acked_ >= t.tick();
        const uint64_t acked = acked_;
        lock.unlock();
        if (done) sendAck(acked, false);
        continue;
      }
    }
    // Inputs first: every sample the totals promise must have been processed before the tick is handled.
    const int64_t gate_start = wallNs();
    const lockstep::Counts totals = fromMsg(t.written());
    if (node_.awaitCounts(totals, kGiveUpOnSamples, &stop_) > 0) node_.count("lockstep_rebases");
    if (wallNs() - gate_start > 200'000'000)
      spdlog::warn("[{}] lock-step: tick {}: inputs took {:.0f} ms to arrive", node_.serviceName(), t.tick(),
                   (wallNs() - gate_start) * 1e-6);
    const int64_t deliver_start = wallNs();
    node_.runDeferred(&totals);  // this tick's inputs, delivered while the activity sleeps
    const int64_t deliver_end = wallNs();
    if (deliver_end - received_wall > 300'000'000)
      spdlog::warn("[{}] lock-step: tick {} handled {:.0f} ms after it arrived (thread wake {:.0f} ms, inputs {:.0f} ms, "
                   "delivery {:.0f} ms)", node_.serviceName(), t.tick(), (deliver_end - received_wall) * 1e-6,
                   (gate_start - received_wall) * 1e-6, (deliver_start - gate_start) * 1e-6,
                   (deliver_end - deliver_start) * 1e-6);
    uint64_t ack = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tick_ = t.tick();
      tick_time_ns_ = t.time_ns();
      grant_ns_ = std::max(t.grant_ns(), t.time_ns());
      last_tick_wall_ns_ = wallNs();
      now_ns_ = std::max(now_ns_, tick_time_ns_);
      if (joined_) {
        if (sleeping_ && (deadline_ns_ <= grant_ns_ || wake_pending_)) {
          if (deadline_ns_ <= grant_ns_) now_ns_ = std::max(now_ns_, deadline_ns_);
          wake_pending_ = false;
          busy_ = true;
          busy_since_ns_ = wallNs();
          release_ = true;  // the activity runs and acknowledges when it sleeps again
        } else if (!busy_) {
          ack = acked_ = tick_;
        }
      }
    }
    cv_.notify_all();
    if (ack != 0) sendAck(ack, false);
  }
}

// ---------------------------------------------------------------- SimClockMaster

SimClockMaster::SimClockMaster(Node& node, Options options)
    : node_(node),
      options_(std::move(options)),
      barrier_(lockstep::Barrier::Options{options_.hold_for, secondsToNs(options_.drop_after)}) {
  tick_writer_ = node_.makeWriter<msg::SimTickPubSubType>(topic::kClockTick, "clock");
  ack_reader_ = node_.makeReader<msg::SimAckPubSubType>(topic::kClockAck, "clock",
                                                        [this](const msg::SimAck& a, const auto&) { onAck(a); });
  setProcessClock(this);
}

SimClockMaster::~SimClockMaster() {
  ack_reader_.reset();
  if (&processClock() == this) setProcessClock(nullptr);
}

std::vector<std::string> SimClockMaster::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, p] : barrier_.participants())
    if (p.active) out.push_back(name);
  return out;
}

void SimClockMaster::onAck(const msg::SimAck& a) {
  const std::string name = a.participant().to_string();
  lockstep::Barrier::AckKind kind;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    kind = barrier_.onAck(name, a.incarnation(), a.tick(), fromMsg(a.written()), a.leaving(), wallNs());
  }
  cv_.notify_all();
  switch (kind) {
    case lockstep::Barrier::AckKind::kJoin:
      spdlog::info("[{}] lock-step: {} joined", node_.serviceName(), name);
      break;
    case lockstep::Barrier::AckKind::kRejoin:
    case lockstep::Barrier::AckKind::kRestart:
      spdlog::info("[{}] lock-step: {} joined again", node_.serviceName(), name);
      node_.count("lockstep_rejoins");
      break;
    case lockstep::Barrier::AckKind::kLeave:
      spdlog::info("[{}] lock-step: {} left", node_.serviceName(), name);
      break;
    case lockstep::Barrier::AckKind::kRepeat:
      break;
  }
}

bool SimClockMaster::advance(int64_t time_ns, int64_t grant_ns) {
  lockstep::Counts totals;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++tick_;
    time_ns_.store(time_ns);
    totals = barrier_.totals(node_.writtenCounts());
  }
  tick_msg_.tick(tick_);
  tick_msg_.time_ns(time_ns);
  tick_msg_.grant_ns(std::max(grant_ns, time_ns));
  tick_msg_.header().stamp_ns(time_ns);
  toMsg(totals, tick_msg_.written());
  tick_writer_->write(tick_msg_);

  const int64_t started = wallNs();
  int64_t settle_from = 0;
  int64_t last_send = started;
  int64_t last_report = started;
  bool reported_stall = false;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    auto missing_start = [this] {
      std::vector<std::string> out;
      if (started_) return out;  // the wait list is for the first step only
      for (const auto& n : options_.wait_for)
        if (!barrier_.joined(n)) out.push_back(n);
      return out;
    };
    if (barrier_.complete(tick_) && missing_start().empty()) {
      if (started_) break;
      // Before the first step: everyone has joined; give discovery a moment to match every writer with its
      // readers (a sample written before that is lost to them), so that runs start alike.
      if (settle_from == 0) settle_from = wallNs();
      if (wallNs() - settle_from >= secondsToNs(options_.settle)) break;
    }
    if (shutdown::requested()) return false;
    cv_.wait_for(lock, std::chrono::milliseconds(20));
    const int64_t now = wallNs();
    if (now - last_send > kResendPeriod) {  // a participant that matched late has not seen this tick yet
      lock.unlock();
      tick_writer_->write(tick_msg_);
      lock.lock();
      last_send = now;
    }
    if (started_ || missing_start().empty()) {
      for (const auto& n : barrier_.dropSilent(tick_, now)) {
        node_.count("lockstep_drops");
        node_.reportError("lock-step: " + n + " silent for " + std::to_string(options_.drop_after) +
                          " s; the simulated clock goes on without it");
      }
    }
    if (now - last_report > kStallReport) {
      std::vector<std::string> waiting = barrier_.waitingFor(tick_);
      for (const auto& n : missing_start())
        if (std::find(waiting.begin(), waiting.end(), n) == waiting.end()) waiting.push_back(n);
      const std::string who = joinNames(waiting);
      if (tick_ == 1 && !who.empty())
        spdlog::info("[{}] lock-step: first tick waits for {}", node_.serviceName(), who);
      else
        spdlog::warn("[{}] lock-step: tick {} waits {:.1f} s for {}", node_.serviceName(), tick_,
                     (now - started) * 1e-9, who);
      if (tick_ > 1 && !reported_stall) {
        node_.count("lockstep_stalls");
        reported_stall = true;
      }
      last_report = now;
    }
  }
  started_ = true;
  if (tick_ > 1) {
    const int64_t waited = wallNs() - started;
    if (waited > kStallReport) stalled_ns_ += waited;
  }
  totals = barrier_.totals(node_.writtenCounts());
  lock.unlock();
  // What the participants wrote for this tick (e.g. the drive's coil command) is in before the plant steps on.
  std::atomic<bool> no_stop{false};
  if (node_.awaitCounts(totals, kGiveUpOnSamples, &no_stop) > 0) node_.count("lockstep_rebases");
  return true;
}

// ---------------------------------------------------------------- ServiceClock

ServiceClock::ServiceClock(Node& node) {
  if (!node.lockstep()) return;
  sim_ = std::make_unique<SimClock>(node);
  setProcessClock(sim_.get());
}

ServiceClock::~ServiceClock() {
  if (!sim_) return;
  sim_->leave();
  setProcessClock(nullptr);
}

}  // namespace rotamag::dds
