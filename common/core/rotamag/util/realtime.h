#pragma once
// Real-time scheduling where the OS permits it (issue 12 "the planner and drive get real-time priority where
// permitted"): SCHED_FIFO for the calling thread, memory locked. Threads created afterwards inherit the policy,
// so a service that calls this before it creates its DDS participant runs the middleware's receive and event
// threads under SCHED_FIFO too: a setpoint is then not held up behind the plant's or the renderer's work.
#include <string>

namespace rotamag {

// Tries SCHED_FIFO at `priority` (clamped to the OS range) and mlockall; false with the reason if not permitted,
// true with a non-empty `why` if the policy is set but memory could not be locked.
bool tryRealtime(int priority, std::string& why);

}  // namespace rotamag
