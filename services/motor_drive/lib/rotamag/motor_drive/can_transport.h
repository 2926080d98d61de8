#pragma once
// The CAN frame transport under the canopen motor port: send a frame, receive one with a timeout. The CiA 402
// axis (cia402_axis.h) only sees this interface, so its state machine and error paths are unit-tested against
// a scripted drive (tests/unit/motor_drive/cia402_fake_drive.h) without a CAN device; SocketCanTransport
// (socketcan_transport.h) is the Linux implementation. docs/drive.md "canopen port".
#include <array>
#include <cstdint>
#include <string>

namespace rotamag::motor {

// A classic CAN 2.0A data frame (11-bit identifier, up to 8 data bytes), as CANopen uses it.
struct CanFrame {
  uint32_t id = 0;  // 11-bit COB-ID
  uint8_t len = 0;  // data length 0..8
  std::array<uint8_t, 8> data{};
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  // Queues one frame for the bus. Throws std::runtime_error when the frame cannot be sent (bus off, no buffer).
  virtual void send(const CanFrame& frame) = 0;
  // Waits up to `timeout` seconds (0 = poll) for one received frame; false on timeout. Throws
  // std::runtime_error on a device error.
  virtual bool receive(CanFrame& frame, double timeout) = 0;
  virtual std::string name() const = 0;
};

// Little-endian packing (CANopen's byte order) into / out of a frame's data.
inline void putU16(CanFrame& f, int at, uint16_t v) {
  f.data[at] = static_cast<uint8_t>(v & 0xFF);
  f.data[at + 1] = static_cast<uint8_t>(v >> 8);
}
inline void putI32(CanFrame& f, int at, int32_t v) {
  const uint32_t u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) f.data[at + i] = static_cast<uint8_t>((u >> (8 * i)) & 0xFF);
}
inline uint16_t getU16(const CanFrame& f, int at) {
  return static_cast<uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}
inline int32_t getI32(const CanFrame& f, int at) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(f.data[at + i]) << (8 * i);
  return static_cast<int32_t>(u);
}

}  // namespace rotamag::motor
