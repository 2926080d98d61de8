#include <stdexcept>

#include <libevdev/libevdev.h>

#include "teleop_events.h"

namespace rotamag::teleop {

uint16_t eventTypeFromName(const std::string& name) {
  const int t = libevdev_event_type_from_name(name.c_str());
  if (t < 0) throw std::invalid_argument("unknown input event type '" + name + "' (EV_KEY, EV_ABS, EV_SYN, ...)");
  return static_cast<uint16_t>(t);
}

uint16_t eventCodeFromName(uint16_t type, const std::string& name) {
  const int c = libevdev_event_code_from_name(type, name.c_str());
  if (c < 0)
    throw std::invalid_argument("unknown " + eventTypeName(type) + " code '" + name + "' (linux/input-event-codes.h)");
  return static_cast<uint16_t>(c);
}

std::string eventTypeName(uint16_t type) {
  const char* n = libevdev_event_type_get_name(type);
  return n ? n : "EV_" + std::to_string(type);
}

std::string eventCodeName(uint16_t type, uint16_t code) {
  const char* n = libevdev_event_code_get_name(type, code);
  return n ? n : std::to_string(code);
}

}  // namespace rotamag::teleop
