// The simulated clock's bookkeeping (rotamag/clock/lockstep.h) and the wall clock's sleep/wake.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "rotamag/clock/clock.h"
#include "rotamag/clock/lockstep.h"

using namespace rotamag;
using namespace rotamag::lockstep;

namespace {
constexpr int64_t kSec = 1'000'000'000;
Barrier::Options opts() { return Barrier::Options{{"coil-drive"}, 2 * kSec}; }
}  // namespace

TEST(LockstepBarrier, CompleteOnlyWhenEveryActiveParticipantAnswered) {
  Barrier b(opts());
  EXPECT_TRUE(b.complete(1));  // nobody joined: nothing to wait for
  EXPECT_EQ(b.onAck("coil-drive", 7, 0, {}, false, 0), Barrier::AckKind::kJoin);
  EXPECT_EQ(b.onAck("field-planner", 9, 0, {}, false, 0), Barrier::AckKind::kJoin);
  EXPECT_FALSE(b.complete(1));
  b.onAck("coil-drive", 7, 1, {}, false, 1);
  EXPECT_FALSE(b.complete(1));
  EXPECT_EQ(b.waitingFor(1), std::vector<std::string>{"field-planner"});
  EXPECT_EQ(b.onAck("field-planner", 9, 1, {}, false, 1), Barrier::AckKind::kRepeat);
  EXPECT_TRUE(b.complete(1));
  EXPECT_FALSE(b.complete(2));
  // An answer for a later tick covers the earlier ones; an old repeat does not move it back.
  b.onAck("coil-drive", 7, 3, {}, false, 2);
  b.onAck("coil-drive", 7, 2, {}, false, 2);
  b.onAck("field-planner", 9, 3, {}, false, 2);
  EXPECT_TRUE(b.complete(3));
}

TEST(LockstepBarrier, SilentOptionalParticipantsAreDroppedButHeldOnesStallTheClock) {
  Barrier b(opts());
  b.onAck("coil-drive", 1, 5, {}, false, 0);
  b.onAck("field-planner", 2, 5, {}, false, 0);
  // Both owe tick 6; after 1 s nobody is dropped, after 3 s only the optional planner.
  EXPECT_TRUE(b.dropSilent(6, 1 * kSec).empty());
  EXPECT_EQ(b.dropSilent(6, 3 * kSec), std::vector<std::string>{"field-planner"});
  EXPECT_TRUE(b.dropSilent(6, 100 * kSec).empty()) << "the drive must never be dropped for silence";
  EXPECT_FALSE(b.complete(6)) << "a silent drive stalls the clock";
  EXPECT_FALSE(b.joined("field-planner"));
  // A dropped participant that answers again joins again.
  EXPECT_EQ(b.onAck("field-planner", 2, 6, {}, false, 4 * kSec), Barrier::AckKind::kRejoin);
  EXPECT_TRUE(b.joined("field-planner"));
  b.onAck("coil-drive", 1, 6, {}, false, 4 * kSec);
  EXPECT_TRUE(b.complete(6));
}

TEST(LockstepBarrier, LeavingParticipantIsNotWaitedFor) {
  Barrier b(opts());
  b.onAck("coil-drive", 1, 3, {}, false, 0);
  b.onAck("localization", 2, 3, {}, false, 0);
  EXPECT_EQ(b.onAck("coil-drive", 1, 3, {}, true, 0), Barrier::AckKind::kLeave);
  b.onAck("localization", 2, 4, {}, false, 0);
  EXPECT_TRUE(b.complete(4));
  EXPECT_FALSE(b.joined("coil-drive"));
}

TEST(LockstepBarrier, TotalsKeepWhatRestartedAndDroppedProcessesWrote) {
  Barrier b(opts());
  b.onAck("coil-drive", 1, 1, {{"rotamag/coil/command", 10}, {"rotamag/drive/status", 2}}, false, 0);
  b.onAck("field-planner", 2, 1, {{"rotamag/field/setpoint", 4}}, false, 0);
  Counts own{{"rotamag/coil/state", 3}, {"rotamag/coil/command", 0}};
  Counts t = b.totals(own);
  EXPECT_EQ(t["rotamag/coil/command"], 10u);
  EXPECT_EQ(t["rotamag/coil/state"], 3u);
  EXPECT_EQ(t["rotamag/field/setpoint"], 4u);
  // The drive restarts (a new incarnation counting from zero): the old one's 10 commands were still written.
  EXPECT_EQ(b.onAck("coil-drive", 99, 0, {{"rotamag/coil/command", 1}}, false, 0), Barrier::AckKind::kRestart);
  t = b.totals(own);
  EXPECT_EQ(t["rotamag/coil/command"], 11u);
  EXPECT_FALSE(b.complete(1)) << "a restarted participant must answer the present tick again";
}

TEST(LockstepCounts, ShortfallAndOffsets) {
  const Counts totals{{"rotamag/device/pose", 30}};
  EXPECT_EQ(shortfall(totals, "rotamag/device/pose", 28, 0), 2u);
  EXPECT_EQ(shortfall(totals, "rotamag/device/pose", 30, 0), 0u);
  EXPECT_EQ(shortfall(totals, "rotamag/device/pose", 25, 5), 0u) << "5 written before this reader matched";
  EXPECT_EQ(shortfall(totals, "rotamag/unknown", 0, 0), 0u) << "a topic nobody counted is not waited for";
  // Satisfied with extra samples from a writer outside the lock-step: the offset shrinks, never below 0.
  EXPECT_EQ(settledOffset(totals, "rotamag/device/pose", 27), 3u);
  EXPECT_EQ(settledOffset(totals, "rotamag/device/pose", 40), 0u);
  EXPECT_FALSE(countedTopic("rotamag/health"));
  EXPECT_FALSE(countedTopic("rotamag/clock/tick"));
  EXPECT_TRUE(countedTopic("rotamag/coil/command"));
}

TEST(WallClock, SleepsUntilTheDeadlineOrAWakeUp) {
  WallClock c;
  const int64_t t0 = c.nowNs();
  EXPECT_TRUE(c.sleepUntil(t0 + 20'000'000));
  EXPECT_GE(c.nowNs() - t0, 20'000'000);
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    c.wake();
  });
  const int64_t t1 = c.nowNs();
  EXPECT_FALSE(c.sleepUntil(t1 + 60 * kSec)) << "a wake-up returns early";
  EXPECT_LT(c.nowNs() - t1, 30 * kSec);
  waker.join();
  EXPECT_FALSE(&processClock() == static_cast<Clock*>(nullptr));
  EXPECT_FALSE(processClock().simulated());
}
