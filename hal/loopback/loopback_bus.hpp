// An in-process CAN bus: every frame one endpoint sends is received by all the others, in
// order, through fixed-size queues (no heap). For frame-level tests without a kernel.
#pragma once
#include <array>
#include <cstddef>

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
  std::size_t dropped() const { return dropped_; }  // frames lost to a full queue

 private:
  friend class LoopbackBus;
  bool push(const CanFrame& frame);
  LoopbackBus* bus_ = nullptr;
  std::array<CanFrame, kQueueFrames> queue_{};
  std::size_t head_ = 0, count_ = 0, dropped_ = 0;
};

class LoopbackBus {
 public:
  // An endpoint attached to this bus; nullptr once kMaxEndpoints are attached.
  Endpoint* attach();
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t time_ns = 0;  // stamped on received frames (tests advance it)

 private:
  friend class Endpoint;
  void deliver(const Endpoint* from, const CanFrame& frame);
  std::array<Endpoint, kMaxEndpoints> endpoints_{};
  std::size_t attached_ = 0;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace jtf::hal::loopback
