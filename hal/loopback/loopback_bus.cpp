#include "hal/loopback/loopback_bus.hpp"

namespace jtf::hal::loopback {

CanStatus Endpoint::send(const CanFrame& frame) {
  if (bus_ == nullptr || !frame_is_valid(frame)) return CanStatus::kError;
  if (bus_off_) return CanStatus::kBusOff;
  const CanStatus status = bus_->deliver(this, frame);
  if (status == CanStatus::kFull) ++send_full_;
  return status;
}

CanStatus Endpoint::receive(CanFrame& frame) {
  if (bus_ == nullptr) return CanStatus::kError;
  if (count_ == 0) return CanStatus::kEmpty;
  frame = queue_[head_];
  head_ = (head_ + 1) % kQueueFrames;
  --count_;
  return CanStatus::kOk;
}

void Endpoint::push(const CanFrame& frame) {
  queue_[(head_ + count_) % kQueueFrames] = frame;
  ++count_;
}

Endpoint* LoopbackBus::attach() {
  if (attached_ == kMaxEndpoints) return nullptr;
  Endpoint* e = &endpoints_[attached_++];
  e->bus_ = this;
  return e;
}

CanStatus LoopbackBus::deliver(const Endpoint* from, const CanFrame& frame) {
  bool full = false;
  for (std::size_t i = 0; i < attached_; ++i) {
    Endpoint& e = endpoints_[i];
    if (&e != from && !e.bus_off_ && !e.has_room()) {
      ++e.dropped_;
      full = true;
    }
  }
  if (full) return CanStatus::kFull;
  // What a receiver sees: the frame as sent, no bytes beyond dlc (none for a remote frame), and
  // the bus's clock.
  CanFrame received;
  received.id = frame.id;
  received.extended = frame.extended;
  received.rtr = frame.rtr;
  received.dlc = frame.dlc;
  if (!frame.rtr)
    for (std::uint8_t b = 0; b < frame.dlc; ++b) received.data[b] = frame.data[b];
  received.timestamp_ns = time_ns;
  for (std::size_t i = 0; i < attached_; ++i) {
    Endpoint& e = endpoints_[i];
    if (&e != from && !e.bus_off_) e.push(received);
  }
  ++frames_sent_;
  return CanStatus::kOk;
}

}  // namespace jtf::hal::loopback
