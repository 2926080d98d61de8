// Issue 11: the CLI's wait for acknowledgements (services/cli/ack_collector.h): which answers count, when the
// wait ends, and the exit codes.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "ack_collector.h"

using namespace rotamag::cli;

TEST(AckCollector, OneDecidingAnswerFromTheOnlyReaderEndsTheWaitAtOnce) {
  AckCollector c(42, 0.3);
  EXPECT_EQ(c.outcome(0.0, 1, false), AckOutcome::kPending);
  c.add(7, {"field-planner", true, false, "another operator's command"}, 0.1);  // not ours
  EXPECT_EQ(c.outcome(0.1, 1, false), AckOutcome::kPending);
  c.add(42, {"field-planner", true, true, ""}, 0.2);
  EXPECT_EQ(c.outcome(0.2, 1, false), AckOutcome::kAccepted);
  EXPECT_EQ(c.report(), "field-planner: accepted\n");
  EXPECT_EQ(ackSummary(c, AckOutcome::kAccepted, "velocity command", 2), "accepted");
  EXPECT_EQ(ackExitCode(AckOutcome::kAccepted), 0);
}

TEST(AckCollector, RejectionWinsAndCarriesTheReason) {
  AckCollector c(42, 0.3);
  c.add(42, {"field-planner", true, false, "velocity command 80.000000 mm/s exceeds max_speed 2.000000 mm/s"}, 0.1);
  const AckOutcome o = c.outcome(0.1, 1, false);
  EXPECT_EQ(o, AckOutcome::kRejected);
  EXPECT_EQ(ackSummary(c, o, "velocity command", 2),
            "rejected: velocity command 80.000000 mm/s exceeds max_speed 2.000000 mm/s");
  EXPECT_EQ(ackExitCode(o), 4);
}

// A stop read by the planner (which does not answer) and two drives: the first drive's answer starts the linger,
// the second drive's within it is included; one rejecting makes the whole command rejected.
TEST(AckCollector, LingersForTheOtherReadersAfterTheFirstDecidingAnswer) {
  AckCollector c(9, 0.3);
  c.add(9, {"coil-drive", true, true, ""}, 1.0);
  EXPECT_EQ(c.outcome(1.1, 3, false), AckOutcome::kPending);  // 1 of 3 readers answered, linger not over
  c.add(9, {"motor-drive", true, false, "drive shutting down"}, 1.2);
  EXPECT_EQ(c.outcome(1.25, 3, false), AckOutcome::kPending);
  EXPECT_EQ(c.outcome(1.31, 3, false), AckOutcome::kRejected);  // linger over
  EXPECT_EQ(c.report(), "coil-drive: accepted\nmotor-drive: rejected: drive shutting down\n");
  // All readers answered: no linger needed.
  AckCollector d(9, 10.0);
  d.add(9, {"coil-drive", true, true, ""}, 1.0);
  d.add(9, {"motor-drive", true, true, ""}, 1.0);
  EXPECT_EQ(d.outcome(1.0, 2, false), AckOutcome::kAccepted);
}

TEST(AckCollector, AnswersFromOtherRolesDoNotDecideAndSilenceTimesOut) {
  AckCollector c(5, 0.3);
  c.add(5, {"field-planner", false, true, ""}, 0.1);  // a planner answering a stop is not the drive
  EXPECT_EQ(c.outcome(5.0, 1, false), AckOutcome::kPending);
  EXPECT_EQ(c.outcome(5.0, 1, true), AckOutcome::kNoAnswer);
  EXPECT_EQ(ackExitCode(AckOutcome::kNoAnswer), 5);
  EXPECT_EQ(ackSummary(c, AckOutcome::kNoAnswer, "stop", 2), "no answer to the stop within 2 s");
}

TEST(AckCollector, ARepeatedAnswerReplacesTheFirstAndIdsAreNeverZero) {
  AckCollector c(3, 0);
  c.add(3, {"coil-drive", true, false, "x"}, 0);
  c.add(3, {"coil-drive", true, true, ""}, 0);
  EXPECT_EQ(c.answers().size(), 1u);
  EXPECT_EQ(c.outcome(0, 5, false), AckOutcome::kAccepted);  // linger 0
  EXPECT_THROW(AckCollector(0, 0.3), std::invalid_argument);
  EXPECT_THROW(AckCollector(1, -1), std::invalid_argument);
  std::set<uint64_t> ids;
  for (int k = 0; k < 1000; ++k) {
    const uint64_t id = newCommandId();
    EXPECT_NE(id, 0u);
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 1000u);  // 64 random bits: a collision here would be a broken generator
}
