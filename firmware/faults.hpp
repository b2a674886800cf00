// Fault bits latched by the supervisor. A fault stays set until servo_clear_faults(), and
// re-latches on the next tick if its cause is still there.
#pragma once
#include <cstdint>

namespace jtf {

enum Fault : std::uint16_t {
  kFaultNone = 0,
  kFaultAdcRail = 1u << 0,        // bridge ADC at a rail: open bridge or saturated in-amp
  kFaultOverload = 1u << 1,       // |tau_J| above the overload limit
  kFaultTorqueRate = 1u << 2,     // |d tau_J / dt| implausibly high (broken wire, glitch)
  kFaultWatchdog = 1u << 3,       // no setpoint within the watchdog timeout
};

// The lowest set bit names the first fault to report; 0 when none.
constexpr std::uint16_t fault_code(std::uint16_t fault_bits) {
  return static_cast<std::uint16_t>(fault_bits & (~fault_bits + 1u));
}

const char* fault_name(std::uint16_t fault_code);

}  // namespace jtf
