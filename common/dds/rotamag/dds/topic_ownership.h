#pragma once
// Exclusive ownership (issue 12 "hot-standby field planner"): on the setpoint topics every reader hears one
// writer only - the alive writer of highest ownership strength - so a standby planner can publish the same
// setpoints beside the primary and the drive follows the primary until it is lost. A writer stops owning when it
// is removed (its participant's lease) or, on the wall clock, when it misses the topic's deadline
// (rotamag/dds/topic_timing.h); then the next-strongest writer's next sample is taken.
//
// Matching rule (DDS RxO): writer and reader must agree on the ownership kind, so every rotamag endpoint on these
// topics is EXCLUSIVE (writers at strength 0 unless they set one); a tool with Fast DDS defaults (SHARED) does not
// match them, and `rotamag echo/hz` choose the kind the discovered writers offer.
#include <string>

namespace rotamag::dds {

// True for the topics whose readers take one writer at a time.
bool exclusiveOwnership(const std::string& topic);

}  // namespace rotamag::dds
