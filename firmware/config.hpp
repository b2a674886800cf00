// The servo core's configuration, with the chapter's defaults. Plain data: validated and put in
// force by servo_configure() (servo.hpp), which keeps the previous configuration on any error.
#pragma once
#include <cstdint>

#include "firmware/biquad.hpp"

namespace jtf {

enum class AntiWindup : std::uint8_t { kClamp, kBackCalculation };
enum class SafeReaction : std::uint8_t { kTorqueOff, kDampedHold };

struct TorqueSensorConfig {
  int adc_bits = 16;                // bipolar ADC resolution
  float adc_full_scale_V = 20.48f;  // ADC input span is +/- this
  // eq. 12: tau_J = alpha tau_S + beta, tau_S the sensor output in V.
  float sensor_gain_Nm_per_V = 1.0f / 0.030f;  // alpha: the chapter's 30 mV/N·m
  float sensor_offset_Nm = 0.0f;               // beta: replaced by the auto-zero at start-up
  int autozero_samples = 1000;  // samples averaged at start-up (motor command zero); 0: none,
                                // sensor_offset_Nm as configured (a joint that starts loaded)
  float autozero_max_velocity_rad_s = 0.05f;  // the auto-zero starts over above this speed
  float overload_Nm = 600.0f;                 // 2 x the 300 N·m nominal
  float max_rate_Nm_per_s = 2.0e5f;           // |d tau_J/dt| above this is implausible
  int max_stale_ticks = 3;  // the same conversion this many ticks in a row: kAdcStale
};

struct EncoderConfig {
  std::int64_t counts_per_rev = 1 << 20;
  float velocity_filter_s = 0.001f;  // first-order filter on the differenced position
};

struct PidConfig {
  float kp = 45.0f;                    // N·m/rad
  float ki = 10.0f;                    // N·m/(rad s)
  float kd = 4.0f;                     // N·m s/rad, on measured velocity
  float output_limit_Nm = 250.0f;      // |u| limit
  float integrator_limit_Nm = 100.0f;  // |integral term| limit
  AntiWindup anti_windup = AntiWindup::kClamp;
  float back_calculation_gain_per_s = 50.0f;  // tracking gain for kBackCalculation
};

// Ranges a setpoint must respect (otherwise kOutOfRange), and the limits' own ranges.
inline constexpr float kMaxSetpointAngleRad = 1.0e4f;
inline constexpr float kMaxSetpointVelocityRadS = 1.0e3f;

struct LimitsConfig {
  float torque_limit_Nm = 300.0f;      // |tau_Md| limit
  float slew_limit_Nm_per_s = 1.0e5f;  // |d tau_Md/dt| limit
  // Joint range: position setpoints are clamped into [position_min_rad, position_max_rad];
  // beyond it by more than position_margin_rad the joint faults (kPositionLimit). The defaults
  // span the whole setpoint range (no limit): set them for a real joint.
  float position_min_rad = -1.0e4f;
  float position_max_rad = 1.0e4f;
  float position_margin_rad = 0.1f;
  float max_velocity_rad_s = 100.0f;     // |omega| above this faults (kOverspeed)
  float max_encoder_step_rad = 0.5f;     // a position step per tick above this is implausible
  float max_following_error_rad = 1.0f;  // position mode: |theta_d - theta| above this ...
  float following_error_s = 0.5f;        // ... this long is a fault (kFollowingError)
  float saturation_s = 0.5f;  // |tau_Md| at the torque limit this long is a fault (kSaturation)
};

struct SupervisorConfig {
  SafeReaction safe_reaction = SafeReaction::kTorqueOff;
  float damped_hold_kd = 5.0f;      // N·m s/rad for kDampedHold
  float watchdog_timeout_s = 0.0f;  // 0 disables the setpoint watchdog
};

struct ServoConfig {
  float rate_Hz = 10000.0f;  // tick rate, 100 Hz .. 50 kHz
  TorqueSensorConfig sensor;
  EncoderConfig encoder;
  PidConfig pid;
  LimitsConfig limits;
  SupervisorConfig supervisor;
  // Q(s) of eq. 26, continuous; designed into biquads at rate_Hz by servo_configure().
  // Default: Q = 1 (num {1}, den {1}).
  ContinuousTf q_filter = {{1.0}, 1, {1.0}, 1};
  double q_prewarp_rad_s = 0.0;  // 0: plain Tustin
};

inline constexpr float kMinRateHz = 100.0f;
inline constexpr float kMaxRateHz = 50000.0f;

}  // namespace jtf
