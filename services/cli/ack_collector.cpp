#include "ack_collector.h"

#include <random>
#include <sstream>
#include <stdexcept>

namespace rotamag::cli {

AckCollector::AckCollector(uint64_t command_id, double linger) : id_(command_id), linger_(linger) {
  if (command_id == 0) throw std::invalid_argument("ack: command_id must be != 0 (0 asks for no answer)");
  if (!(linger >= 0)) throw std::invalid_argument("ack: linger must be >= 0 s");
}

void AckCollector::add(uint64_t command_id, const AckAnswer& answer, double now) {
  if (command_id != id_) return;  // another operator's command
  bool replaced = false;
  for (AckAnswer& a : answers_) {
    if (a.responder == answer.responder) {
      a = answer;
      replaced = true;
    }
  }
  if (!replaced) answers_.push_back(answer);
  if (answer.decides && !decided_) {
    decided_ = true;
    first_decided_ = now;
  }
}

AckOutcome AckCollector::outcome(double now, int readers, bool timed_out) const {
  if (!decided_) return timed_out ? AckOutcome::kNoAnswer : AckOutcome::kPending;
  const bool all = static_cast<int>(answers_.size()) >= readers;
  if (!all && !timed_out && now - first_decided_ < linger_) return AckOutcome::kPending;
  for (const AckAnswer& a : answers_)
    if (!a.accepted) return AckOutcome::kRejected;
  return AckOutcome::kAccepted;
}

std::string AckCollector::report() const {
  std::ostringstream o;
  for (const AckAnswer& a : answers_) {
    o << a.responder << ": " << (a.accepted ? "accepted" : "rejected: " + a.reason) << "\n";
  }
  return o.str();
}

int ackExitCode(AckOutcome outcome) {
  switch (outcome) {
    case AckOutcome::kAccepted: return 0;
    case AckOutcome::kRejected: return 4;
    default: return 5;
  }
}

std::string ackSummary(const AckCollector& c, AckOutcome outcome, const std::string& what, double timeout) {
  switch (outcome) {
    case AckOutcome::kAccepted: return "accepted";
    case AckOutcome::kRejected:
      for (const AckAnswer& a : c.answers())
        if (!a.accepted) return "rejected: " + a.reason;
      return "rejected";
    default: {
      std::ostringstream o;
      o << "no answer to the " << what << " within " << timeout << " s";
      return o.str();
    }
  }
}

uint64_t newCommandId() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<uint64_t>(rd()) << 32) ^ rd());
  uint64_t id = 0;
  while (id == 0) id = g();
  return id;
}

}  // namespace rotamag::cli
