// SocketCAN backend of hal::CanBus (Linux): a raw CAN socket, kernel filters, non-blocking
// send/receive, error frames (bus-off, restarts, controller problems) counted and reported,
// receive timestamps from the kernel, link state and restart through libsocketcan.
#pragma once
#include <cstdint>
#include <string>

#include "hal/can.hpp"

namespace jtf::hal::linux_can {

struct CanFilter {
  std::uint32_t id, mask;  // kernel semantics: (received_id & mask) == (id & mask)
};

struct SocketCanStats {
  std::uint64_t received = 0, sent = 0, send_full = 0, send_errors = 0;
  std::uint64_t error_frames = 0, bus_off_events = 0, restarts = 0;
};

class SocketCan final : public CanBus {
 public:
  SocketCan() = default;
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  // Opens `interface` (e.g. "vcan0", "can0"). With filters, only matching standard frames pass
  // the kernel (error frames always do). Returns false and sets `error` on failure.
  bool open(const std::string& interface, const CanFilter* filters, int filter_count,
            std::string& error);
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  CanStatus send(const CanFrame& frame) override;
  // Data frames only; error frames are consumed here and update stats() and bus_off().
  CanStatus receive(CanFrame& frame) override;

  bool bus_off() const { return bus_off_; }
  // The kernel's error frames give the bus-off state, not the counters (known = false).
  CanErrorCounters error_counters() const override {
    CanErrorCounters c;
    c.bus_off = bus_off_;
    return c;
  }
  const SocketCanStats& stats() const { return stats_; }
  // Controller state by libsocketcan ("error-active", "bus-off", ...; "unknown" on vcan).
  std::string link_state() const;
  // Asks the kernel to restart a bus-off controller (needs CAP_NET_ADMIN). False on failure.
  bool restart();

 private:
  int fd_ = -1;
  std::string interface_;
  bool bus_off_ = false;
  SocketCanStats stats_;
};

}  // namespace jtf::hal::linux_can
