#pragma once
// Deadline and liveliness of the periodic streams whose silence means something (issue 12 "DDS QoS where it carries
// meaning"): the middleware reports a silent peer as well as the services' own watchdogs do. Both are three nominal
// periods of the shipped rates (deploy/config): a reader counts each silence on its node's health
// ("deadline_missed:<topic>", "liveliness_lost:<topic>"); what to do about it stays with the watchdogs.
//
// Matching rule (DDS RxO): a reader's requested deadline / lease must be >= what the writer offers, and a
// MANUAL_BY_TOPIC request needs a MANUAL_BY_TOPIC offer. So every rotamag writer offers the values below always,
// and a reader requests them only on the wall clock: a simulated-clock (lock-step) reader, whose peers pause for
// the lock-step by design, and any outside tool with Fast DDS defaults (infinite, automatic) still match.
#include <chrono>
#include <string>

namespace rotamag::dds {

struct TopicTiming {
  std::chrono::nanoseconds deadline{0};          // 0: none. A writer offers a sample at least this often.
  std::chrono::nanoseconds liveliness_lease{0};  // 0: automatic, infinite. Else MANUAL_BY_TOPIC: every write
                                                 // asserts it, so a writer whose loop stalls is lost, not only one
                                                 // whose process dies.
};

// The timing of `topic` (docs/topics.md "Deadlines and liveliness"); zero for topics without one.
TopicTiming topicTiming(const std::string& topic);

}  // namespace rotamag::dds
