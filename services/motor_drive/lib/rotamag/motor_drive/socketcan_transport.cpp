#include "rotamag/motor_drive/socketcan_transport.h"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rotamag::motor {
namespace {

std::runtime_error sysError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

SocketCanTransport::SocketCanTransport(const std::string& interface) : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw std::runtime_error("socketcan: interface name '" + interface + "' must have 1.." +
                             std::to_string(IFNAMSIZ - 1) + " characters");
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0)
    throw std::runtime_error("socketcan: no CAN interface '" + interface + "' (" + std::strerror(errno) +
                             "; e.g. ip link set " + interface + " up type can bitrate 1000000)");
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw sysError("socketcan: socket(PF_CAN, SOCK_RAW, CAN_RAW) for '" + interface + "'");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const std::runtime_error e = sysError("socketcan: bind to '" + interface + "'");
    ::close(fd_);
    fd_ = -1;
    throw e;
  }
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void SocketCanTransport::send(const CanFrame& f) {
  if (f.len > 8 || f.id > CAN_SFF_MASK)
    throw std::runtime_error("socketcan " + interface_ + ": bad frame (id " + std::to_string(f.id) + ", len " +
                             std::to_string(f.len) + ")");
  can_frame raw{};
  raw.can_id = f.id;
  raw.can_dlc = f.len;
  std::memcpy(raw.data, f.data.data(), f.len);
  const ssize_t n = ::write(fd_, &raw, sizeof(raw));
  if (n != static_cast<ssize_t>(sizeof(raw))) throw sysError("socketcan " + interface_ + ": write");
}

bool SocketCanTransport::receive(CanFrame& f, double timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout <= 0 ? 0 : static_cast<int>(std::ceil(timeout * 1e3));
  while (true) {
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw sysError("socketcan " + interface_ + ": poll");
    if (r == 0) return false;
    break;
  }
  can_frame raw{};
  const ssize_t n = ::read(fd_, &raw, sizeof(raw));
  if (n != static_cast<ssize_t>(sizeof(raw))) throw sysError("socketcan " + interface_ + ": read");
  if (raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) {
    // Not a CANopen data frame (extended id, remote request, error frame): report as nothing received.
    return false;
  }
  f.id = raw.can_id & CAN_SFF_MASK;
  f.len = raw.can_dlc > 8 ? 8 : raw.can_dlc;
  f.data.fill(0);
  std::memcpy(f.data.data(), raw.data, f.len);
  return true;
}

}  // namespace rotamag::motor
