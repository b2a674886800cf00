// Monotonic time for the loop runner (the servo core itself counts ticks).
#pragma once
#include <cstdint>

namespace jtf::hal {

class Clock {
 public:
  // Nanoseconds since an arbitrary start, never decreasing.
  virtual std::uint64_t now_ns() = 0;

 protected:
  ~Clock() = default;
};

}  // namespace jtf::hal
