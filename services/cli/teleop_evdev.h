#pragma once
// A gamepad or joystick through the Linux input API (libevdev, Debian's libevdev-dev): /dev/input/eventN, read
// without blocking, poll() up to the caller's deadline; a SYN_DROPPED is resynchronised as libevdev documents.
#include <string>

#include "rotamag/clock/clock.h"
#include "teleop_events.h"

struct libevdev;

namespace rotamag::teleop {

class EvdevSource final : public InputEventSource {
 public:
  // Throws std::runtime_error (with errno's text) if the node cannot be opened or is not an input device.
  EvdevSource(const std::string& path, Clock& clock);
  ~EvdevSource() override;
  EvdevSource(const EvdevSource&) = delete;
  EvdevSource& operator=(const EvdevSource&) = delete;

  Status next(int64_t deadline_ns, InputEvent& event) override;
  AxisRange axisRange(uint16_t code) const override;
  std::string name() const override;

 private:
  std::string path_;
  Clock& clock_;
  int fd_ = -1;
  libevdev* dev_ = nullptr;
  bool syncing_ = false;
};

}  // namespace rotamag::teleop
