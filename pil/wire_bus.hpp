// A two-ended CAN wire for the processor-in-the-loop scenario: the joint's node on one end
// (a hal::CanBus), the scenario's scripted host on the other. Fixed queues, no heap: the
// hal/loopback bus (8 endpoints x 512 frames) does not fit the board's RAM.
#pragma once
#include <array>
#include <cstddef>

#include "hal/can.hpp"

namespace jtf::pil {

class WireBus final : public hal::CanBus {
 public:
  static constexpr std::size_t kDepth = 32;

  // The node's side (hal/can.hpp contract: invalid -> kError, full -> kFull).
  hal::CanStatus send(const hal::CanFrame& frame) override {
    if (!hal::frame_is_valid(frame)) return hal::CanStatus::kError;
    return push(to_host_, frame) ? hal::CanStatus::kOk : hal::CanStatus::kFull;
  }
  hal::CanStatus receive(hal::CanFrame& frame) override {
    return pop(to_node_, frame) ? hal::CanStatus::kOk : hal::CanStatus::kEmpty;
  }
  // The scripted host's side.
  bool host_send(const hal::CanFrame& frame) { return push(to_node_, frame); }
  bool host_receive(hal::CanFrame& frame) { return pop(to_host_, frame); }

 private:
  struct Queue {
    std::array<hal::CanFrame, kDepth> frames{};
    std::size_t head = 0, count = 0;
  };
  static bool push(Queue& q, const hal::CanFrame& frame) {
    if (q.count == kDepth) return false;
    hal::CanFrame f = frame;
    for (std::size_t i = f.rtr ? 0 : f.dlc; i < 8; ++i) f.data[i] = 0;  // remote: no data
    q.frames[(q.head + q.count) % kDepth] = f;
    ++q.count;
    return true;
  }
  static bool pop(Queue& q, hal::CanFrame& frame) {
    if (q.count == 0) return false;
    frame = q.frames[q.head];
    q.head = (q.head + 1) % kDepth;
    --q.count;
    return true;
  }
  Queue to_node_, to_host_;
};

}  // namespace jtf::pil
