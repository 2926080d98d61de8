#include "rotamag/clock/lockstep.h"

#include <algorithm>

namespace rotamag::lockstep {

Barrier::Barrier(Options options) : options_(std::move(options)) {}

bool Barrier::holds(const std::string& name) const {
  return std::find(options_.hold_for.begin(), options_.hold_for.end(), name) != options_.hold_for.end();
}

Barrier::AckKind Barrier::onAck(const std::string& name, uint64_t incarnation, uint64_t seq, const Counts& written,
                                bool leaving, int64_t wall_ns) {
  written_[{name, incarnation}] = written;
  auto [it, inserted] = participants_.try_emplace(name);
  Participant& p = it->second;
  AckKind kind = AckKind::kRepeat;
  if (inserted) {
    kind = AckKind::kJoin;
  } else if (p.incarnation != incarnation) {
    kind = AckKind::kRestart;  // a new process under the same name
    p.acked = 0;
  } else if (!p.active && !leaving) {
    kind = AckKind::kRejoin;
  }
  p.incarnation = incarnation;
  p.hold = holds(name);
  p.acked = std::max(p.acked, seq);
  p.last_heard_ns = wall_ns;
  p.active = !leaving;
  if (leaving) kind = AckKind::kLeave;
  return kind;
}

bool Barrier::complete(uint64_t seq) const {
  for (const auto& [name, p] : participants_)
    if (p.active && p.acked < seq) return false;
  return true;
}

std::vector<std::string> Barrier::waitingFor(uint64_t seq) const {
  std::vector<std::string> out;
  for (const auto& [name, p] : participants_)
    if (p.active && p.acked < seq) out.push_back(name);
  return out;
}

std::vector<std::string> Barrier::dropSilent(uint64_t seq, int64_t wall_ns) {
  std::vector<std::string> out;
  for (auto& [name, p] : participants_) {
    if (!p.active || p.hold || p.acked >= seq) continue;
    if (wall_ns - p.last_heard_ns > options_.drop_after_ns) {
      p.active = false;
      out.push_back(name);
    }
  }
  return out;
}

bool Barrier::joined(const std::string& name) const {
  auto it = participants_.find(name);
  return it != participants_.end() && it->second.active;
}

Counts Barrier::totals(const Counts& own) const {
  Counts t = own;
  for (const auto& [key, counts] : written_)
    for (const auto& [topic, n] : counts) t[topic] += n;
  return t;
}

uint64_t shortfall(const Counts& totals, const std::string& topic, uint64_t processed, uint64_t offset) {
  auto it = totals.find(topic);
  if (it == totals.end()) return 0;
  const uint64_t due = it->second > offset ? it->second - offset : 0;
  return due > processed ? due - processed : 0;
}

uint64_t settledOffset(const Counts& totals, const std::string& topic, uint64_t processed) {
  auto it = totals.find(topic);
  if (it == totals.end()) return 0;
  return it->second > processed ? it->second - processed : 0;
}

bool countedTopic(const std::string& topic) {
  return topic.rfind("rotamag/clock/", 0) != 0 && topic != "rotamag/health";
}

}  // namespace rotamag::lockstep
