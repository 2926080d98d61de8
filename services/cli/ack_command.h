#pragma once
// Sends one operator command and waits (bounded) for its acknowledgement on rotamag/operator/ack (issue 11,
// docs/cli.md "Acknowledgements"). The sample's command_id is set here; the answers are collected by
// AckCollector (ack_collector.h).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "ack_collector.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/operatorPubSubTypes.h"

namespace rotamag::cli {

struct AckWait {
  double match_timeout = 5.0;  // [s] for a service to read the command (--wait)
  double timeout = 2.0;        // [s] for its answer once sent (--timeout)
  double linger = 0.3;         // [s] for the other readers' answers after the first deciding one
  bool answer = true;          // false (--no-ack): send and exit 0, as before acknowledgements
};

// Exit codes: 0 accepted, 3 nobody reads the command (or DDS refused it), 4 rejected, 5 no answer in time.
template <class PubSubT, class T>
int sendAcknowledged(const char* topic, T& sample, const std::string& what, msg::AckResponder decides,
                     const AckWait& w) {
  using Clock = std::chrono::steady_clock;
  dds::Node node("rotamag-cli");
  const uint64_t id = newCommandId();
  sample.command_id(id);
  AckCollector acks(id, w.linger);
  std::mutex m;
  std::condition_variable cv;
  const auto t0 = Clock::now();
  auto secs = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto reader = node.makeReader<msg::OperatorAckPubSubType>(
      dds::topic::kOperatorAck, "command", [&](const msg::OperatorAck& a, const auto&) {
        std::lock_guard<std::mutex> l(m);
        acks.add(a.command_id(), {a.responder().to_string(), a.role() == decides, a.accepted(), a.reason().to_string()},
                 secs());
        cv.notify_all();
      });
  auto writer = node.template makeWriter<PubSubT>(topic, "command");
  const auto match = std::chrono::milliseconds(static_cast<int>(w.match_timeout * 1000));
  if (!writer->waitForMatch(match)) {
    std::cerr << "rotamag: no subscriber for " << topic << " within " << w.match_timeout
              << " s (is the service running on domain " << node.domain() << "?)" << std::endl;
    return 3;
  }
  // Volatile: a reader that matches after the write never gets the command (a stop the drive got but the planner
  // did not). Discovery of the other readers finishes within moments of the first: wait until the count settles.
  for (int n = writer->matched(); secs() < w.match_timeout;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    const int now = writer->matched();
    if (now == n) break;
    n = now;
  }
  if (!w.answer) {
    if (!writer->write(sample)) {
      std::cerr << "rotamag: DDS refused the " << what << std::endl;
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // reliable delivery before the participant goes
    std::cout << "sent " << what << " (no answer awaited)" << std::endl;
    return 0;
  }
  // The answer comes back on another topic: its writer must have matched too, or a volatile answer is lost. A
  // service that never answers (built before acknowledgements) still gets the command; the operator is told.
  const double ack_match = std::min(w.match_timeout, w.timeout);
  if (reader->waitForMatch(std::chrono::milliseconds(static_cast<int>(ack_match * 1000))))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the other readers' answer writers
  const int readers = writer->matched();
  if (!writer->write(sample)) {
    std::cerr << "rotamag: DDS refused the " << what << std::endl;
    return 3;
  }
  const double deadline = secs() + w.timeout;
  AckOutcome outcome = AckOutcome::kPending;
  {
    // Volatile and reliable, the command can still be lost in discovery's last moment: our writer has matched the
    // service's reader, but that reader has not matched our writer yet, and drops it (seen under load: a stop
    // answered, the next enable never read). Nobody answering for 1 s, the same command (same command_id) goes
    // again; every answered command is idempotent for its responder (stop, enable, velocity, goal, cancel, magnet
    // task; a path whose answer alone was lost would restart from its first waypoint).
    double sent_at = secs();
    std::unique_lock<std::mutex> l(m);
    while ((outcome = acks.outcome(secs(), readers, secs() >= deadline)) == AckOutcome::kPending) {
      cv.wait_for(l, std::chrono::milliseconds(20));
      if (acks.answers().empty() && secs() - sent_at >= 1.0 && secs() < deadline) {
        l.unlock();
        writer->write(sample);
        l.lock();
        sent_at = secs();
      }
    }
  }
  // One answer: "accepted (field-planner)"; several (a stop read by two drives): one line each, then the verdict.
  const auto& answers = acks.answers();
  if (answers.size() > 1) std::cout << acks.report();
  std::ostream& out = outcome == AckOutcome::kAccepted ? std::cout : std::cerr;
  out << ackSummary(acks, outcome, what, w.timeout);
  if (answers.size() == 1) out << " (" << answers.front().responder << ")";
  out << std::endl;
  return ackExitCode(outcome);
}

}  // namespace rotamag::cli
