#pragma once
// Input events for `rotamag teleop` (issue 11, docs/cli.md "Teleop"): the Linux input API's (type, code, value)
// triples with their time, and the source they come from (a gamepad through libevdev, or a recorded stream
// replayed on the teleop's clock, teleop_replay.h) behind one interface, so the mapping is tested without a device.
#include <cstdint>
#include <string>

namespace rotamag::teleop {

struct InputEvent {
  double time = 0;     // [s] the source's stamp (the kernel's for a device, the recording's for a replay)
  uint16_t type = 0;   // EV_KEY, EV_ABS, EV_SYN ... (linux/input-event-codes.h)
  uint16_t code = 0;   // BTN_TL, ABS_X ...
  int32_t value = 0;
};

// An absolute axis' range as the device reports it (struct input_absinfo).
struct AxisRange {
  int32_t minimum = -32768;
  int32_t maximum = 32767;
};

class InputEventSource {
 public:
  enum class Status { kEvent, kTimeout, kEnd };
  virtual ~InputEventSource() = default;
  // The next event, waiting at most until `deadline_ns` on the teleop's clock: kEvent (filled in), kTimeout
  // (deadline reached or woken) or kEnd (the device is gone).
  virtual Status next(int64_t deadline_ns, InputEvent& event) = 0;
  // The range of absolute axis `code`; throws std::invalid_argument if the source has no such axis.
  virtual AxisRange axisRange(uint16_t code) const = 0;
  virtual std::string name() const = 0;
};

// libevdev's names ("EV_ABS", "ABS_X", "BTN_TL") both ways; throws std::invalid_argument naming an unknown one.
uint16_t eventTypeFromName(const std::string& name);
uint16_t eventCodeFromName(uint16_t type, const std::string& name);
std::string eventTypeName(uint16_t type);
std::string eventCodeName(uint16_t type, uint16_t code);

}  // namespace rotamag::teleop
