// The rotor position encoder (motor side of the torque sensor).
#pragma once
#include <cstdint>

namespace jtf::hal {

class Encoder {
 public:
  // Multi-turn position in counts (counts_per_rev per revolution, set in the servo config).
  virtual std::int64_t read_counts() = 0;

 protected:
  ~Encoder() = default;
};

}  // namespace jtf::hal
