// The torque sensor's bridge ADC: one conversion of the in-amp output, as signed counts.
#pragma once
#include <cstdint>

namespace jtf::hal {

class BridgeAdc {
 public:
  // The latest conversion, in counts of a bipolar ADC (two's complement, full scale
  // +/- 2^(bits-1)). Never blocks: returns the most recent completed conversion.
  virtual std::int32_t read_counts() = 0;
  // A number that changes with every new conversion (1, 2, ..., skipping 0 when it wraps), of
  // the conversion read_counts() returned: the same number tick after tick means the ADC stopped
  // (data-ready lost). 0: this backend does not count, and the staleness check is off.
  virtual std::uint32_t conversion_sequence() { return 0; }

 protected:
  ~BridgeAdc() = default;
};

}  // namespace jtf::hal
