#include "teleop_evdev.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <libevdev/libevdev.h>

namespace rotamag::teleop {

EvdevSource::EvdevSource(const std::string& path, Clock& clock) : path_(path), clock_(clock) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open the input device: " + std::strerror(errno));
  const int rc = libevdev_new_from_fd(fd_, &dev_);
  if (rc < 0) {
    ::close(fd_);
    throw std::runtime_error(path + ": not an input device: " + std::strerror(-rc));
  }
}

EvdevSource::~EvdevSource() {
  if (dev_) libevdev_free(dev_);
  if (fd_ >= 0) ::close(fd_);
}

InputEventSource::Status EvdevSource::next(int64_t deadline_ns, InputEvent& event) {
  while (true) {
    input_event ev{};
    const int rc = libevdev_next_event(dev_, syncing_ ? LIBEVDEV_READ_FLAG_SYNC : LIBEVDEV_READ_FLAG_NORMAL, &ev);
    if (rc == LIBEVDEV_READ_STATUS_SYNC) {
      syncing_ = true;  // events dropped by the kernel: libevdev replays the device's present state
    } else if (rc == -EAGAIN) {
      if (syncing_) {
        syncing_ = false;
        continue;
      }
      const int64_t left_ms = (deadline_ns - clock_.nowNs()) / 1'000'000;
      if (left_ms <= 0) return Status::kTimeout;
      pollfd p{fd_, POLLIN, 0};
      const int n = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left_ms, 100)));
      if (n < 0 && errno != EINTR) return Status::kEnd;
      if (n > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return Status::kEnd;  // unplugged
      if (n <= 0) return Status::kTimeout;  // the caller re-checks its deadlines and shutdown
      continue;
    } else if (rc < 0) {
      return Status::kEnd;  // -ENODEV: unplugged
    }
    if (rc == LIBEVDEV_READ_STATUS_SUCCESS || rc == LIBEVDEV_READ_STATUS_SYNC) {
      event.time = ev.input_event_sec + ev.input_event_usec * 1e-6;
      event.type = ev.type;
      event.code = ev.code;
      event.value = ev.value;
      return Status::kEvent;
    }
  }
}

AxisRange EvdevSource::axisRange(uint16_t code) const {
  const input_absinfo* a = libevdev_get_abs_info(dev_, code);
  if (!a)
    throw std::invalid_argument(path_ + " (" + name() + ") has no axis " + eventCodeName(EV_ABS, code));
  return {a->minimum, a->maximum};
}

std::string EvdevSource::name() const {
  const char* n = libevdev_get_name(dev_);
  return n ? n : path_;
}

}  // namespace rotamag::teleop
