#include "hal/loopback/loopback_bus.hpp"

namespace jtf::hal::loopback {

CanStatus Endpoint::send(const CanFrame& frame) {
  if (bus_ == nullptr || frame.dlc > 8) return CanStatus::kError;
  bus_->deliver(this, frame);
  return CanStatus::kOk;
}

CanStatus Endpoint::receive(CanFrame& frame) {
  if (count_ == 0) return CanStatus::kEmpty;
  frame = queue_[head_];
  head_ = (head_ + 1) % kQueueFrames;
  --count_;
  return CanStatus::kOk;
}

bool Endpoint::push(const CanFrame& frame) {
  if (count_ == kQueueFrames) {
    ++dropped_;
    return false;
  }
  queue_[(head_ + count_) % kQueueFrames] = frame;
  ++count_;
  return true;
}

Endpoint* LoopbackBus::attach() {
  if (attached_ == kMaxEndpoints) return nullptr;
  Endpoint* e = &endpoints_[attached_++];
  e->bus_ = this;
  return e;
}

void LoopbackBus::deliver(const Endpoint* from, const CanFrame& frame) {
  ++frames_sent_;
  CanFrame stamped = frame;
  stamped.timestamp_ns = time_ns;
  for (std::size_t i = 0; i < attached_; ++i)
    if (&endpoints_[i] != from) endpoints_[i].push(stamped);
}

}  // namespace jtf::hal::loopback
