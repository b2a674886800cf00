// Fault bits latched by the supervisor. A fault stays set until servo_clear_faults(), and
// re-latches on the next tick if its cause is still there. The latched set is a FaultBits value
// (one bit per Fault, as sent in TELEMETRY_STATE and HEARTBEAT); common/enum_bits.hpp gives
// bit(), has() and lowest_bit(). Every fault disables the servo and commands the safe reaction
// (supervisor.safe_reaction: torque off, or a damped hold) in the tick that latches it.
#pragma once
#include <cstdint>

#include "common/enum_bits.hpp"

namespace jtf {

enum class Fault : std::uint16_t {
  kNone = 0,
  kAdcRail = 1u << 0,          // bridge ADC at a rail: open bridge or saturated in-amp
  kOverload = 1u << 1,         // |tau_J| above the overload limit
  kTorqueRate = 1u << 2,       // |d tau_J / dt| implausibly high (broken wire, glitch)
  kWatchdog = 1u << 3,         // no setpoint within the watchdog timeout
  kEncoderError = 1u << 4,     // the encoder's check failed, or its position jumped implausibly
  kAdcStale = 1u << 5,         // no new bridge ADC conversion for several ticks
  kOverrun = 1u << 6,          // a tick did not finish before the next one was due
  kOverspeed = 1u << 7,        // |omega| above limits.max_velocity_rad_s
  kPositionLimit = 1u << 8,    // theta beyond the position limits and their margin
  kNotFinite = 1u << 9,        // a NaN or Inf inside the tick (it never reaches the motor)
  kDriveFault = 1u << 10,      // the motor drive reports a fault (or failed its bring-up)
  kDriveLost = 1u << 11,       // the drive's heartbeat or its process data stopped
  kBusOff = 1u << 12,          // the robot bus controller went bus-off
  kFollowingError = 1u << 13,  // |theta_d - theta| too large for too long (position mode)
  kSaturation = 1u << 14,      // tau_Md at the torque limit for too long
};

using FaultBits = std::uint16_t;

// The fault to report first: the lowest set bit; Fault::kNone when healthy.
constexpr Fault fault_code(FaultBits fault_bits) { return lowest_bit<Fault>(fault_bits); }

// Each fault's name, how it is detected and how it clears: the one table (docs/config.md, the
// CAN doc, the DBC and docs/faults.md are generated from it).
struct FaultName {
  Fault fault;
  const char* name;
  const char* detection;  // what latches it, and where
  const char* clearing;   // what must be true for CLEAR_FAULTS to clear it for good
};
// clang-format off
inline constexpr FaultName kFaultNames[] = {
  {Fault::kNone, "none", "", ""},
  {Fault::kAdcRail, "adc_rail",
   "tick: a bridge ADC conversion at either rail (open bridge, saturated in-amp)",
   "the conversions back inside the rails"},
  {Fault::kOverload, "overload", "tick: |tau_J| > sensor.overload_Nm",
   "|tau_J| back under the overload limit"},
  {Fault::kTorqueRate, "torque_rate", "tick: |d tau_J/dt| > sensor.max_rate_Nm_per_s",
   "none (a transient): clears at once"},
  {Fault::kWatchdog, "watchdog",
   "tick: no setpoint for supervisor.watchdog_timeout_s while enabled",
   "none: clears at once (the servo stays disabled until enabled again)"},
  {Fault::kEncoderError, "encoder_error",
   "tick: the encoder's reading_failed() (parity, its error flag), or a position step beyond "
   "limits.max_encoder_step_rad", "the encoder's readings good and plausible again"},
  {Fault::kAdcStale, "adc_stale",
   "tick: the ADC's conversion_sequence() unchanged for sensor.max_stale_ticks ticks (3; the "
   "board: data-ready lost)",
   "conversions arriving again"},
  {Fault::kOverrun, "overrun",
   "reported: a tick not finished before the next was due (board timer, PIL)",
   "none: clears at once"},
  {Fault::kOverspeed, "overspeed", "tick: |omega| > limits.max_velocity_rad_s",
   "|omega| back under the limit"},
  {Fault::kPositionLimit, "position_limit",
   "tick: theta outside [position_min_rad - margin, position_max_rad + margin]",
   "theta back inside the limits and their margin"},
  {Fault::kNotFinite, "not_finite",
   "tick: NaN or Inf in tau_J, theta, omega, Q(s) tau_J, u or tau_Md (the command is 0)",
   "the tick's values finite again (Q's state is reset by CLEAR_FAULTS)"},
  {Fault::kDriveFault, "drive_fault",
   "tick: the motor drive reports a fault (CiA 402: fault state, a failed bring-up SDO)",
   "the drive out of its fault (fault reset), or brought up again"},
  {Fault::kDriveLost, "drive_lost",
   "tick: the drive's heartbeat or its process data stopped (CiA 402 master timeouts)",
   "the drive heard again"},
  {Fault::kBusOff, "bus_off", "node: the robot bus controller is bus-off",
   "the controller back on the bus"},
  {Fault::kFollowingError, "following_error",
   "tick: |theta_d - theta| > limits.max_following_error_rad for limits.following_error_s (a "
   "leaky count: also when swinging out there more than half the time) "
   "(position mode; e.g. a sensor gain calibrated too high, which makes Q tau_J run away)",
   "none: clears at once (enable again near the setpoint)"},
  {Fault::kSaturation, "saturation",
   "tick: |tau_Md| at limits.torque_limit_Nm for limits.saturation_s (a leaky count, as above)",
   "none: clears at once"},
};
// clang-format on

// The name of kFaultNames, or "unknown".
const char* to_string(Fault fault);

}  // namespace jtf
