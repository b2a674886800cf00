// Parameters readable and writable by index over CAN (PARAM_READ / PARAM_WRITE / PARAM_ACK).
// Gains and limits go through servo_configure() (validated; the old value stays on a
// rejection). Q(s) biquads are written into a pending cascade and put in force by writing 1 to
// q.commit, which checks every section's stability first.
#pragma once
#include <cstdint>

namespace jtf::can {

enum class ParamStatus : std::uint8_t {
  kOk = 0,
  kUnknownIndex = 1,
  kBadValue = 2,
  kReadOnly = 3,
  kRefused = 4,     // not now (e.g. a rate change while enabled)
  kSaveFailed = 5,
};

struct ParamSpec {
  std::uint16_t index;
  const char* name;
  const char* unit;
  bool writable;
};

// Indices 20..39: Q section s (0..3), delta-form coefficient c (b0 B1 B2 A1 A2, see
// firmware/biquad.hpp) at 20 + 5 s + c.
inline constexpr std::uint16_t kQCoefficientBase = 20;

// clang-format off
inline constexpr ParamSpec kParams[] = {
  {0, "pid.kp", "N·m/rad", true},
  {1, "pid.ki", "N·m/(rad s)", true},
  {2, "pid.kd", "N·m s/rad", true},
  {3, "pid.output_limit_Nm", "N·m", true},
  {4, "pid.integrator_limit_Nm", "N·m", true},
  {5, "limits.torque_limit_Nm", "N·m", true},
  {6, "limits.slew_limit_Nm_per_s", "N·m/s", true},
  {7, "supervisor.watchdog_timeout_s", "s", true},
  {8, "supervisor.safe_reaction", "0 torque off, 1 damped hold", true},
  {9, "supervisor.damped_hold_kd", "N·m s/rad", true},
  {10, "telemetry_rate_Hz", "Hz", true},
  {11, "heartbeat_rate_Hz", "Hz", true},
  {12, "calibration.sensor_gain_Nm_per_V", "N·m/V", true},
  {13, "calibration.sensor_offset_Nm", "N·m", false},
  {14, "servo.rate_Hz", "Hz", false},
  {15, "node_id", "", false},
  {16, "node.frames_accepted", "frames", false},
  {17, "node.frames_rejected", "frames", false},
  {18, "node.frames_other_nodes", "frames", false},
  {40, "q.gain", "", true},
  {41, "q.count", "sections", true},
  {42, "q.commit", "write 1", true},
};
// clang-format on

inline constexpr int kParamCount = static_cast<int>(sizeof(kParams) / sizeof(kParams[0]));

// The spec for an index, or nullptr; Q coefficients (20..39) get a shared spec.
const ParamSpec* find_param(std::uint16_t index);

}  // namespace jtf::can
