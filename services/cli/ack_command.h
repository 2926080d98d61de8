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
  // Discovery of the other readers finishes within moments of the first: wait until the count settles, so that
  // `readers` below counts them (the verdict waits for their answers; a late one still gets the command).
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
    // Delivered to every matched reader (each acknowledges it at the protocol level) before the participant goes.
    if (!writer->waitForAcknowledgments(std::chrono::milliseconds(static_cast<int>(w.timeout * 1000)))) {
      std::cerr << "rotamag: the " << what << " was sent, but not every reader confirmed receiving it within "
                << w.timeout << " s" << std::endl;
    }
    std::cout << "sent " << what << " (no answer awaited)" << std::endl;
    return 0;
  }
  // The answer comes back on another topic (transient-local too: an answer written before our reader matched its
  // writer still arrives). A service that never answers still gets the command; the operator is told.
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
    // Reliable and transient-local: a reader our writer has matched but that has not yet matched our writer (the
    // last moment of discovery; seen under load) drops the first copy and asks for it once it matches. So the
    // command is written once: a second copy would be applied twice (a path would restart from its first waypoint).
    std::unique_lock<std::mutex> l(m);
    while ((outcome = acks.outcome(secs(), readers, secs() >= deadline)) == AckOutcome::kPending)
      cv.wait_for(l, std::chrono::milliseconds(20));
  }
  // The deciding answer can come before every reader has the command (a stop the drive answered while the planner's
  // reader was still matching our writer): transient-local, that reader gets it when it matches, as long as this
  // writer lives. Stay until every matched reader acknowledged it at the protocol level, bounded by --timeout.
  if (!writer->waitForAcknowledgments(std::chrono::milliseconds(static_cast<int>(std::max(0.1, w.timeout) * 1000))))
    std::cerr << "rotamag: not every reader of " << topic << " confirmed receiving the " << what << " within "
              << w.timeout << " s" << std::endl;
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
