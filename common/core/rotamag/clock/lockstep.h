#pragma once
// Lock-step bookkeeping of the simulated clock, free of DDS (docs/decisions.md "Simulated clock").
//
// The plant simulator is the clock master. For tick s (model time T_s) it publishes every output of T_s, then
// tick s with the totals of samples written so far per topic by every lock-step participant (and itself), and
// waits until every participant has acknowledged s. A participant handles tick s once each of its readers has
// processed the samples the totals promise (so nothing in flight is missed, whatever the order in which DDS
// delivers different topics), runs the work due up to the tick's grant, writes its outputs, and acknowledges s
// with its own cumulative written counts. Data written while handling tick s is therefore seen by its readers at
// tick s+1: one tick per hop, deterministically.
//
// Barrier: who takes part (joined by a first acknowledgement, gone by a leaving acknowledgement; optional
// participants silent for longer than drop_after are dropped, while those in hold_for stall the clock: a coil
// drive that stops answering must stop time, not let the plant run on without it).
// ReaderGate: the per-reader count check with a re-base for samples that can never arrive (written before the
// reader matched its writer).
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rotamag::lockstep {

// Cumulative samples written per topic, sorted by topic name.
using Counts = std::map<std::string, uint64_t>;

class Barrier {
 public:
  struct Options {
    std::vector<std::string> hold_for;  // never dropped for silence: the clock stalls until they answer
    int64_t drop_after_ns = 2'000'000'000;  // wall time an optional participant may stay silent while awaited
  };
  struct Participant {
    uint64_t incarnation = 0;
    uint64_t acked = 0;        // highest tick acknowledged
    int64_t last_heard_ns = 0; // wall
    bool active = false;
    bool hold = false;
  };
  enum class AckKind { kRepeat, kJoin, kRejoin, kRestart, kLeave };

  explicit Barrier(Options options);

  // An acknowledgement of tick `seq` (0 = joining before any tick was seen) with the sender's cumulative
  // written counts. Returns what it meant for membership.
  AckKind onAck(const std::string& name, uint64_t incarnation, uint64_t seq, const Counts& written, bool leaving,
                int64_t wall_ns);
  // Every active participant has acknowledged `seq`.
  bool complete(uint64_t seq) const;
  // Active participants that have not acknowledged `seq` yet.
  std::vector<std::string> waitingFor(uint64_t seq) const;
  // Optional participants that owe `seq` and were silent for longer than drop_after: made inactive, returned.
  std::vector<std::string> dropSilent(uint64_t seq, int64_t wall_ns);
  bool joined(const std::string& name) const;
  bool holds(const std::string& name) const;
  const std::map<std::string, Participant>& participants() const { return participants_; }

  // Totals per topic: `own` plus every incarnation's latest counts (dropped and restarted ones included: what
  // they wrote was written).
  Counts totals(const Counts& own) const;

 private:
  Options options_;
  std::map<std::string, Participant> participants_;
  std::map<std::pair<std::string, uint64_t>, Counts> written_;  // (name, incarnation) -> latest counts
};

// How many samples a reader of `topic` still lacks: totals[topic] - offset - processed (0 if none).
uint64_t shortfall(const Counts& totals, const std::string& topic, uint64_t processed, uint64_t offset);
// The offset after a given-up check (a re-base): what of the totals this reader will never see.
uint64_t settledOffset(const Counts& totals, const std::string& topic, uint64_t processed);

// Topics the lock-step does not count: liveliness and health run on the wall clock, and the clock's own topics.
bool countedTopic(const std::string& topic);

}  // namespace rotamag::lockstep
