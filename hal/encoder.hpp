// The rotor position encoder (motor side of the torque sensor).
#pragma once
#include <cstdint>

namespace jtf::hal {

class Encoder {
 public:
  // Multi-turn position in counts (counts_per_rev per revolution, set in the servo config).
  virtual std::int64_t read_counts() = 0;
  // The latest reading failed the device's own check (parity, its error flag): read_counts()
  // then holds the last good position. A backend without such checks never fails.
  virtual bool reading_failed() { return false; }

 protected:
  ~Encoder() = default;
};

}  // namespace jtf::hal
