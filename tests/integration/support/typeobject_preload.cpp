// LD_PRELOAD shim for Fast DDS's stock discovery server (`fastdds discovery`, fast-discovery-server 2.9).
// The server builds a DynamicType from every TypeObject its clients announce (PDP::check_and_notify_type_discovery)
// and crashes (SIGSEGV in TypeObjectFactory::get_sequence_identifier, seen in gdb) on the first type with a sequence
// of a struct it has never registered: rotamag's Health and PositionGoal (eProsima/Fast-DDS #3296, docs/dds.md
// "Discovery server"). Loaded into the server, this registers rotamag's TypeObjects in its TypeObjectFactory before
// main(), as every rotamag process does for itself (rotamag::msg::registerAllTypeObjects, generated from idl/).
#include "rotamag/msg/all_type_objects.h"

namespace {
__attribute__((constructor)) void registerRotamagTypeObjects() { rotamag::msg::registerAllTypeObjects(); }
}  // namespace
