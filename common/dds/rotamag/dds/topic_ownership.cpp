#include "rotamag/dds/topic_ownership.h"

#include "rotamag/dds/node.h"

namespace rotamag::dds {

bool exclusiveOwnership(const std::string& topic) {
  // One planner steers the field (or the magnet) at a time: the primary, else the most senior standby.
  return topic == topic::kFieldSetpoint || topic == topic::kMagnetSetpoint;
}

}  // namespace rotamag::dds
