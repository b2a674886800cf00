// A CAN controller: classic CAN 2.0 frames, sent and received without blocking.
// Backends are siblings: hal/loopback (in-process bus for tests), hal/linux (SocketCAN), the
// board's bxCAN later.
#pragma once
#include <cstdint>

namespace jtf::hal {

struct CanFrame {
  std::uint32_t id = 0;          // 11-bit (standard) or 29-bit (extended) identifier
  bool extended = false;
  bool rtr = false;              // remote request (no data)
  std::uint8_t dlc = 0;          // 0..8 data bytes
  std::uint8_t data[8] = {};
  std::uint64_t timestamp_ns = 0;  // receive time on the backend's clock, 0 when unknown
};

enum class CanStatus : std::uint8_t {
  kOk = 0,
  kEmpty,      // receive: no frame waiting
  kFull,       // send: the transmit queue is full, frame dropped
  kBusOff,     // the controller is bus-off (send refused until it recovers)
  kError,      // any other failure (the backend counts and reports it)
};

class CanBus {
 public:
  virtual CanStatus send(const CanFrame& frame) = 0;
  virtual CanStatus receive(CanFrame& frame) = 0;

 protected:
  ~CanBus() = default;
};

}  // namespace jtf::hal
