// The torque sensor's bridge ADC: one conversion of the in-amp output, as signed counts.
#pragma once
#include <cstdint>

namespace jtf::hal {

class BridgeAdc {
 public:
  // The latest conversion, in counts of a bipolar ADC (two's complement, full scale
  // +/- 2^(bits-1)). Never blocks: returns the most recent completed conversion.
  virtual std::int32_t read_counts() = 0;

 protected:
  ~BridgeAdc() = default;
};

}  // namespace jtf::hal
