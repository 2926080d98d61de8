#pragma once
// The simulated clock on DDS (docs/decisions.md "Simulated clock"; the bookkeeping is rotamag/clock/lockstep.h).
//
//   rotamag/clock/tick (SimClockMaster -> everyone)   model time reached, its outputs written, totals per topic
//   rotamag/clock/ack  (each SimClock  -> the master) done with a tick, own written counts
//
// SimClockMaster runs in the plant simulator: advance() publishes a tick and returns once every participant has
// acknowledged it and the plant's own readers have processed what the participants wrote meanwhile.
// SimClock runs in every other process. Until join() it only follows the published time (a CLI waiting "for 5 s"
// waits 5 s of model time, and the plant never waits for it). After join() the process takes part: it
// acknowledges every tick, once its activity (the one thread that calls sleepUntil, i.e. the service loop) is
// asleep with nothing due up to the tick's grant. Inputs are gated: a tick is handled only once this process's
// readers have processed every sample the tick's totals promise.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rotamag/clock/clock.h"
#include "rotamag/clock/lockstep.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/clock.h"

namespace rotamag::dds {

class SimClock final : public Clock {
 public:
  explicit SimClock(Node& node);
  ~SimClock() override;  // leaves the lock-step (orderly) and stops the clock thread
  SimClock(const SimClock&) = delete;
  SimClock& operator=(const SimClock&) = delete;

  // From now on the plant waits for this process at every tick. Waits for the first tick (model time starts
  // there); returns without joining on shutdown. The calling thread becomes the activity and holds the present
  // tick until its first sleepUntil.
  void join();
  // Leave the lock-step (also done by the destructor): the plant no longer waits for this process.
  void leave();
  bool joined() const;

  int64_t nowNs() override;
  bool sleepUntil(int64_t deadline_ns) override;
  void wake() override;
  bool simulated() const override { return true; }

  // Blocks (wall time) until a first tick arrives; false after `timeout`.
  bool waitStarted(std::chrono::milliseconds timeout);

 private:
  void loop();  // clock thread: gate inputs, release the activity or acknowledge
  void sendAck(uint64_t tick, bool leaving);

  Node& node_;
  const uint64_t incarnation_;
  std::unique_ptr<Writer<msg::SimAck>> ack_writer_;
  std::unique_ptr<Reader<msg::SimTick>> tick_reader_;
  std::mutex ack_mutex_;  // one acknowledgement at a time (activity and clock thread)
  msg::SimAck ack_msg_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
  msg::SimTick pending_tick_;
  int64_t pending_wall_ns_ = 0;  // diagnostics
  uint64_t tick_ = 0;          // latest tick handled
  int64_t tick_time_ns_ = 0;
  int64_t grant_ns_ = 0;
  int64_t now_ns_ = 0;
  uint64_t acked_ = 0;
  bool joined_ = false;
  bool sleeping_ = false;      // the activity waits in sleepUntil
  bool busy_ = false;          // the activity holds the present tick (returned from sleepUntil)
  int64_t deadline_ns_ = 0;
  bool wake_pending_ = false;
  bool release_ = false;
  int64_t busy_since_ns_ = 0;  // wall, diagnostics
  int64_t last_tick_wall_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class SimClockMaster final : public Clock {
 public:
  struct Options {
    std::vector<std::string> wait_for;  // participants that must have joined before the first step
    std::vector<std::string> hold_for;  // never dropped for silence (the clock stalls): the drives
    double drop_after = 2.0;            // [s wall] an optional participant this silent is dropped
    double settle = 0.5;                // [s wall] held at the first tick once everyone joined (discovery)
  };
  SimClockMaster(Node& node, Options options);
  ~SimClockMaster() override;

  // Model time `time_ns` is reached and every output of it is written: publishes the tick and waits until every
  // participant acknowledged it and this process's readers processed what the participants wrote. Participants
  // may advance to grant_ns. False if shutdown was requested while waiting.
  bool advance(int64_t time_ns, int64_t grant_ns);

  int64_t nowNs() override { return time_ns_.load(); }
  bool sleepUntil(int64_t deadline_ns) override { return deadline_ns <= time_ns_.load(); }
  void wake() override {}
  bool simulated() const override { return true; }

  uint64_t ticks() const { return tick_; }
  double stalledSeconds() const { return stalled_ns_ * 1e-9; }  // wall time spent waiting beyond 1 s
  std::vector<std::string> participants() const;

 private:
  void onAck(const msg::SimAck& a);

  Node& node_;
  Options options_;
  std::unique_ptr<Writer<msg::SimTick>> tick_writer_;
  std::unique_ptr<Reader<msg::SimAck>> ack_reader_;
  msg::SimTick tick_msg_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  lockstep::Barrier barrier_;
  uint64_t tick_ = 0;
  bool started_ = false;  // the first tick was answered by everyone in wait_for
  std::atomic<int64_t> time_ns_{0};
  int64_t stalled_ns_ = 0;
};

// The process clock of a service: a SimClock installed as processClock() when the node is in lock-step
// (ROTAMAG_CLOCK=sim), else the wall clock. join() makes the service a lock-step participant.
class ServiceClock {
 public:
  explicit ServiceClock(Node& node);
  ~ServiceClock();  // leaves the lock-step, restores the wall clock
  Clock& get() { return processClock(); }
  bool simulated() const { return sim_ != nullptr; }
  void join() {
    if (sim_) sim_->join();
  }
  SimClock* sim() { return sim_.get(); }

 private:
  std::unique_ptr<SimClock> sim_;
};

}  // namespace rotamag::dds
