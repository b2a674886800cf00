// Fault bits latched by the supervisor. A fault stays set until servo_clear_faults(), and
// re-latches on the next tick if its cause is still there. The latched set is a FaultBits value
// (one bit per Fault, as sent in TELEMETRY_STATE and HEARTBEAT); common/enum_bits.hpp gives
// bit(), has() and lowest_bit().
#pragma once
#include <cstdint>

#include "common/enum_bits.hpp"

namespace jtf {

enum class Fault : std::uint16_t {
  kNone = 0,
  kAdcRail = 1u << 0,     // bridge ADC at a rail: open bridge or saturated in-amp
  kOverload = 1u << 1,    // |tau_J| above the overload limit
  kTorqueRate = 1u << 2,  // |d tau_J / dt| implausibly high (broken wire, glitch)
  kWatchdog = 1u << 3,    // no setpoint within the watchdog timeout
  // Detected outside the tick and reported through servo_report_faults() (supervisor.hpp):
  kEncoderError = 1u << 4,  // the encoder's reading failed its check (parity, error flag)
  kAdcStale = 1u << 5,      // no new bridge ADC conversion for several ticks (data-ready lost)
  kOverrun = 1u << 6,       // a tick did not finish before the next one was due
};

using FaultBits = std::uint16_t;

// The fault to report first: the lowest set bit; Fault::kNone when healthy.
constexpr Fault fault_code(FaultBits fault_bits) { return lowest_bit<Fault>(fault_bits); }

// Each fault's name, as docs/config.md, the CAN doc and the DBC give it: the one table.
struct FaultName {
  Fault fault;
  const char* name;
};
inline constexpr FaultName kFaultNames[] = {
    {Fault::kNone, "none"},          {Fault::kAdcRail, "adc_rail"},
    {Fault::kOverload, "overload"},  {Fault::kTorqueRate, "torque_rate"},
    {Fault::kWatchdog, "watchdog"},  {Fault::kEncoderError, "encoder_error"},
    {Fault::kAdcStale, "adc_stale"}, {Fault::kOverrun, "overrun"},
};

// The name of kFaultNames, or "unknown".
const char* to_string(Fault fault);

}  // namespace jtf
