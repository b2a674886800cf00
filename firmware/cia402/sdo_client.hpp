// An SDO client for expedited transfers (CiA 301 7.2.4): one request in flight, its response
// matched by index/subindex, a timeout counted in ticks (on expiry the client sends abort
// 0x05040000 itself, as CiA 301 asks), and the server's abort code kept for the report.
#pragma once
#include <cstdint>

#include "firmware/cia402/canopen_frames.hpp"
#include "hal/can.hpp"

namespace jtf::canopen {

enum class SdoStatus : std::uint8_t {
  kIdle,      // nothing requested since the last acknowledge()
  kBusy,      // request sent, waiting for the response
  kDone,      // response received (upload: value() and size() hold the data)
  kAborted,   // the server aborted (abort_code()), or the response was malformed
  kTimedOut,  // no response within the timeout; abort 0x05040000 sent
};
const char* to_string(SdoStatus status);

class SdoClient {
 public:
  void configure(std::uint8_t node, std::uint32_t timeout_ticks);

  // Start a transfer; false (nothing sent) when one is already in flight or the bus refused
  // the frame.
  bool download(hal::CanBus& bus, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                std::uint8_t size);
  bool upload(hal::CanBus& bus, std::uint16_t index, std::uint8_t sub);

  // Offer a received frame; true when it was this client's response (consumed).
  bool on_frame(hal::CanBus& bus, const hal::CanFrame& frame);
  // Once per tick: counts the timeout of a transfer in flight.
  void tick(hal::CanBus& bus);
  // Back to kIdle after a result has been read.
  void acknowledge() { status_ = SdoStatus::kIdle; }

  SdoStatus status() const { return status_; }
  std::uint32_t value() const { return value_; }
  std::uint8_t size() const { return size_; }
  std::uint32_t abort_code() const { return abort_code_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subindex() const { return sub_; }

 private:
  bool start(hal::CanBus& bus, const hal::CanFrame& request, bool upload);
  void fail(hal::CanBus& bus, std::uint32_t code);

  std::uint8_t node_ = 1;
  std::uint32_t timeout_ticks_ = 100;
  SdoStatus status_ = SdoStatus::kIdle;
  bool upload_ = false;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t elapsed_ = 0;
  std::uint32_t value_ = 0;
  std::uint8_t size_ = 0;
  std::uint32_t abort_code_ = 0;
};

}  // namespace jtf::canopen
