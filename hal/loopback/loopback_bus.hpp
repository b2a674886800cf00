// An in-process CAN bus: every frame one endpoint sends is received by all the others, in
// order, through fixed-size queues (no heap). For frame-level tests without a kernel.
//
// It gives the answers of the hal::CanBus contract (hal/can.hpp). The bus has no transmit queue
// of its own: send() puts the frame straight into the receive queue of every other endpoint, so
// its transmit queue is full when one of those receive queues is full. send() then answers
// kFull and no endpoint gets the frame (all or nothing, like a frame that never left the
// controller); the full endpoint counts it in dropped(), the sender in send_full(). So an
// endpoint that is attached and never read (a forgotten spy) holds up the whole bus after
// kQueueFrames frames: read every endpoint you attach.
// set_bus_off() plays a controller that went bus-off (and recovered): it sends nothing (kBusOff)
// and receives nothing new, and does not hold up the others' frames.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can.hpp"

namespace jtf::hal::loopback {

inline constexpr std::size_t kQueueFrames = 512;
inline constexpr std::size_t kMaxEndpoints = 8;

class LoopbackBus;

class Endpoint final : public CanBus {
 public:
  CanStatus send(const CanFrame& frame) override;
  CanStatus receive(CanFrame& frame) override;
  std::size_t pending() const { return count_; }
  // Frames refused because this endpoint's receive queue was full (their sender got kFull).
  std::size_t dropped() const { return dropped_; }
  // Sends this endpoint had refused with kFull.
  std::size_t send_full() const { return send_full_; }
  // Bus-off (true) and recovery (false), as a controller's error counters would decide.
  void set_bus_off(bool off) { bus_off_ = off; }
  bool bus_off() const { return bus_off_; }
  // No error counters; the bus-off state set above (known = false).
  CanErrorCounters error_counters() const override {
    CanErrorCounters c;
    c.bus_off = bus_off_;
    return c;
  }

 private:
  friend class LoopbackBus;
  bool has_room() const { return count_ < kQueueFrames; }
  void push(const CanFrame& frame);
  LoopbackBus* bus_ = nullptr;
  std::array<CanFrame, kQueueFrames> queue_{};
  std::size_t head_ = 0, count_ = 0, dropped_ = 0, send_full_ = 0;
  bool bus_off_ = false;
};

class LoopbackBus {
 public:
  // An endpoint attached to this bus; nullptr once kMaxEndpoints are attached.
  Endpoint* attach();
  std::uint64_t frames_sent() const { return frames_sent_; }  // frames delivered (kOk sends)
  std::uint64_t time_ns = 0;  // stamped on received frames (tests advance it)

 private:
  friend class Endpoint;
  // Delivers to every other endpoint that is not bus-off, or to none (kFull).
  CanStatus deliver(const Endpoint* from, const CanFrame& frame);
  std::array<Endpoint, kMaxEndpoints> endpoints_{};
  std::size_t attached_ = 0;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace jtf::hal::loopback
