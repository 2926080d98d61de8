#pragma once
// The operator's side of command acknowledgements (issue 11, docs/cli.md "Acknowledgements"), DDS-free: the
// answers on rotamag/operator/ack to one command id, and when the wait is over. The command is decided by the
// service it is meant for (the planner for velocity, goal, path, cancel and magnet tasks; the drives for stop and
// enable): the wait ends once such a service answered and every other reader of the command had its chance
// (all answered, or `linger` passed since the first answer), or at the timeout.
#include <cstdint>
#include <string>
#include <vector>

namespace rotamag::cli {

struct AckAnswer {
  std::string responder;   // the service's name
  bool decides = false;    // from the role the command is meant for (planner / drive)
  bool accepted = false;
  std::string reason;
};

enum class AckOutcome { kPending, kAccepted, kRejected, kNoAnswer };

class AckCollector {
 public:
  // `command_id` != 0; `linger` [s] >= 0.
  AckCollector(uint64_t command_id, double linger);

  // An acknowledgement arrived at `now` [s, any monotonic clock]: kept if it answers this command (one per
  // responder: a repeated answer replaces the first).
  void add(uint64_t command_id, const AckAnswer& answer, double now);

  // The state at `now`, with `readers` services reading the command (matched readers: the most answers there can
  // be) and `timed_out` once the caller's deadline passed. Rejected if any answer rejects it.
  AckOutcome outcome(double now, int readers, bool timed_out) const;

  const std::vector<AckAnswer>& answers() const { return answers_; }
  uint64_t commandId() const { return id_; }
  // One line per answer: "<responder>: accepted" or "<responder>: rejected: <reason>".
  std::string report() const;

 private:
  uint64_t id_;
  double linger_;
  std::vector<AckAnswer> answers_;
  bool decided_ = false;    // a deciding service answered
  double first_decided_ = 0;
};

// Prints the result line ("accepted", "rejected: <reason>", "no answer ...") and returns the exit code:
// 0 accepted, 4 rejected, 5 no answer from a service that decides within the timeout.
int ackExitCode(AckOutcome outcome);
std::string ackSummary(const AckCollector& c, AckOutcome outcome, const std::string& what, double timeout);

// A fresh non-zero command id (random: two operators' CLIs never share one).
uint64_t newCommandId();

}  // namespace rotamag::cli
