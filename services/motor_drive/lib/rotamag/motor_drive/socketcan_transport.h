#pragma once
// CanTransport over Linux SocketCAN: a raw PF_CAN socket (linux/can/raw.h) bound to one interface (can0, vcan0
// ...), receive with a poll() timeout. Opening a missing interface throws a std::runtime_error that names it.
#include <string>

#include "rotamag/motor_drive/can_transport.h"

namespace rotamag::motor {

class SocketCanTransport : public CanTransport {
 public:
  // Throws std::runtime_error if the interface does not exist or the socket cannot be bound.
  explicit SocketCanTransport(const std::string& interface);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  void send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, double timeout) override;
  std::string name() const override { return "socketcan:" + interface_; }

 private:
  std::string interface_;
  int fd_ = -1;
};

}  // namespace rotamag::motor
