#pragma once
// A recorded input event stream, replayed on the teleop's clock (issue 11): tests and the simulated bench run
// `rotamag teleop --replay FILE` with no input device; `rotamag teleop --record FILE` writes one from a gamepad.
// Text, one item per line:
//   # a comment
//   axis ABS_X -32768 32767        the device's range of an absolute axis (its absinfo minimum, maximum)
//   0.250 EV_KEY BTN_TL 1          an event: seconds from the start of the recording, type, code, value
// Events in time order. After the last one the source stays silent (as a device nobody touches), it never ends.
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "rotamag/clock/clock.h"
#include "teleop_events.h"

namespace rotamag::teleop {

struct EventRecording {
  std::map<uint16_t, AxisRange> axes;
  std::vector<InputEvent> events;
};

// Throws std::invalid_argument "path:line: why" for a malformed line, unknown names or events out of order.
EventRecording parseEventRecording(std::istream& in, const std::string& source);
EventRecording loadEventRecording(const std::string& path);
void writeAxisLine(std::ostream& out, uint16_t code, const AxisRange& r);
void writeEventLine(std::ostream& out, const InputEvent& e);

class ReplaySource final : public InputEventSource {
 public:
  // Times count from the first next() call, on `clock` (model time on a simulated bench).
  ReplaySource(EventRecording recording, Clock& clock, std::string name = "replay");
  Status next(int64_t deadline_ns, InputEvent& event) override;
  AxisRange axisRange(uint16_t code) const override;
  std::string name() const override { return name_; }
  bool finished() const { return index_ >= rec_.events.size(); }

 private:
  EventRecording rec_;
  Clock& clock_;
  std::string name_;
  bool started_ = false;
  int64_t start_ns_ = 0;
  std::size_t index_ = 0;
};

}  // namespace rotamag::teleop
