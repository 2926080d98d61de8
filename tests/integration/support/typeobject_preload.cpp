// LD_PRELOAD shim for Fast DDS's stock discovery server (`fastdds discovery`, fast-discovery-server 2.9).
// The server builds a DynamicType from every TypeObject its clients announce (PDP::check_and_notify_type_discovery)
// and crashes (SIGSEGV in TypeObjectFactory::get_sequence_identifier, seen in gdb) on the first type with a sequence
// of a struct it has never registered: rotamag's Health and PositionGoal (eProsima/Fast-DDS #3296, docs/dds.md
// "Discovery server"). Loaded into the server, this registers rotamag's TypeObjects in its TypeObjectFactory before
// main(), as every rotamag process does for itself (rotamag/dds/node.cpp registerAllTypeObjects).
#include "rotamag/msg/cameraTypeObject.h"
#include "rotamag/msg/clockTypeObject.h"
#include "rotamag/msg/coilTypeObject.h"
#include "rotamag/msg/commonTypeObject.h"
#include "rotamag/msg/deviceTypeObject.h"
#include "rotamag/msg/healthTypeObject.h"
#include "rotamag/msg/magnetTypeObject.h"

namespace {
__attribute__((constructor)) void registerRotamagTypeObjects() {
  registercommonTypes();
  registercoilTypes();
  registerdeviceTypes();
  registercameraTypes();
  registermagnetTypes();
  registerhealthTypes();
  registerclockTypes();
}
}  // namespace
