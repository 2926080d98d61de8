#pragma once
// Hot standby (issue 12): several field planners may run; the drive follows the one whose setpoint writer has
// the highest ownership strength (exclusive ownership, rotamag/dds/topic_ownership.h). The strength is the
// planner's seniority: the earlier a planner started, the stronger it is, and of two started in the same second
// the one started as primary. So a standby takes over when the primary is lost, and a primary that is restarted
// afterwards rejoins as the junior: it never takes the field from the planner that kept it, whatever its own
// (idle, or stale) setpoint would be. Strength 0 is left to other writers (tests, tools): any planner outranks them.
#include <cstdint>

namespace rotamag {

// The ownership strength of a planner started at `start_unix_s` (seconds since 1970, the wall clock) as primary
// or standby. Strictly decreasing in the start time; at equal start times, primary > standby; always >= 1.
uint32_t plannerOwnershipStrength(int64_t start_unix_s, bool primary);

}  // namespace rotamag
