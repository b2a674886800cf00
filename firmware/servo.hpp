// The servo core: its state, the tick (servo_tick.cpp) and the commands that act on it
// (servo_commands.cpp). No heap, no exceptions; the tick's work is bounded.
#pragma once
#include <cstdint>

#include "firmware/biquad.hpp"
#include "firmware/config.hpp"
#include "firmware/config_check.hpp"
#include "firmware/faults.hpp"
#include "firmware/pid.hpp"
#include "firmware/torque_sensor.hpp"
#include "hal/servo_hal.hpp"

namespace jtf {

enum class Mode : std::uint8_t { kDisabled = 0, kTorque = 1, kPosition = 2 };

enum class CommandResult : std::uint8_t {
  kOk = 0,
  kNotFinite,   // NaN or Inf in the command: ignored
  kOutOfRange,  // a value outside its range: ignored
  kFaulted,     // a fault is latched: clear it first
  kNotReady,    // the start-up auto-zero has not finished
};
const char* to_string(CommandResult result);

struct PositionSetpoint {
  float theta_rad = 0.0f;
  float omega_rad_s = 0.0f;  // velocity feedforward
  float tau_ff_Nm = 0.0f;    // torque feedforward
};

// The tick's constants that depend on the configuration alone, computed when it is put in
// force (servo_init, servo_configure) by the expressions the tick would evaluate: the same
// bits, without the divisions in every tick. dt_s is Servo::dt_s, 1 / rate_Hz.
struct TickConstants {
  float rad_per_count = 0.0f;               // kTwoPiF / counts_per_rev
  int cpr_shift = -1;                       // log2 counts_per_rev for a power of two, else -1
  float theta_fault_min_rad = 0.0f;         // position_min_rad - position_margin_rad
  float theta_fault_max_rad = 0.0f;         // position_max_rad + position_margin_rad
  std::uint32_t following_error_ticks = 0;  // following_error_s in ticks
  std::uint32_t saturation_ticks = 0;       // saturation_s in ticks
  float velocity_blend = 0.0f;              // dt_s / (velocity_filter_s + dt_s): the filter's gain
  float slew_step_Nm = 0.0f;                // slew_limit_Nm_per_s * dt_s: the slew limit per tick
  TorqueSensorScale sensor_scale;           // torque_sensor_scale(config.sensor)
};
TickConstants tick_constants(const ServoConfig& config);

struct Servo {
  ServoConfig config;
  BiquadCascade q_filter;   // Q(z), designed from config.q_filter at config.rate_Hz
  TickConstants constants;  // tick_constants(config)
  float dt_s = 1.0e-4f;

  // Measurements of the latest tick.
  TorqueSensorState sensor;
  std::int64_t encoder_counts = 0;
  bool have_encoder = false;
  float theta_rad = 0.0f;
  float omega_rad_s = 0.0f;
  std::uint32_t adc_sequence = 0;     // the last conversion_sequence() seen
  std::uint32_t adc_stale_ticks = 0;  // ticks in a row it stayed the same

  // Control state.
  Mode mode = Mode::kDisabled;
  bool jtf_enabled = true;
  PositionSetpoint position_setpoint;
  float torque_setpoint_Nm = 0.0f;
  BiquadState q_state;
  PidState pid;

  // Outputs of the latest tick.
  float q_feedforward_Nm = 0.0f;  // Q(s) tau_J
  float u_Nm = 0.0f;              // position loop (or torque setpoint) output
  float tau_motor_cmd_Nm = 0.0f;  // tau_Md after limits, sent to the motor

  FaultBits faults = 0;  // latched fault bits (faults.hpp)
  std::uint32_t ticks = 0;
  std::uint32_t ticks_since_setpoint = 0;
  std::uint32_t following_error_ticks = 0;  // leaky count of ticks beyond the following error
  std::uint32_t saturated_ticks = 0;        // leaky count of ticks at the torque limit
  // CLEAR_FAULTS so far (servo_clear_faults): what a device with faults of its own (the drive
  // master, servo_drive.hpp) follows to clear them too.
  std::uint16_t clear_requests = 0;
};

// First configuration: validates, resets all state and starts the auto-zero.
ConfigStatus servo_init(Servo& servo, const ServoConfig& config);

// Later configuration changes: validated first; on any error nothing changes. Changing
// rate_Hz or the sensor's ADC settings requires the servo to be disabled.
ConfigStatus servo_configure(Servo& servo, const ServoConfig& config);

// One tick at config.rate_Hz on the devices' latest readings (servo_tick.cpp): updates the
// servo and returns the motor command tau_Md (also left in servo.tau_motor_cmd_Nm).
// What one tick reads from its devices (hal/): the servo_tick() below fills it.
struct TickInputs {
  std::int32_t adc_counts = 0;
  std::uint32_t adc_sequence = 0;  // BridgeAdc::conversion_sequence(); 0: not counted
  std::int64_t encoder_counts = 0;
  bool encoder_failed = false;  // Encoder::reading_failed()
  hal::MotorStatus motor;       // MotorCommand::status(), before this tick's command
};
float servo_tick_on(Servo& servo, const TickInputs& in);

// One tick at config.rate_Hz: reads the bridge ADC, the encoder and the motor's status, runs
// servo_tick_on() and commands the motor. Devices of any type with the HAL's read_counts() and
// command_torque() (hal/): called through the interfaces for a hal::ServoHal, directly (and
// inlined) for a backend's final device classes.
// What a tick reads from its devices, in the order it reads them. (A braced list evaluates its
// elements in order: the counts, then the sequence of the conversion just read.)
template <class Adc, class Encoder, class Motor>
TickInputs read_tick_inputs(Adc& bridge_adc, Encoder& encoder, const Motor& motor) {
  return TickInputs{bridge_adc.read_counts(), bridge_adc.conversion_sequence(),
                    encoder.read_counts(), encoder.reading_failed(), motor.status()};
}
template <class Adc, class Encoder, class Motor>
void servo_tick(Servo& servo, Adc& bridge_adc, Encoder& encoder, Motor& motor) {
  motor.command_torque(servo_tick_on(servo, read_tick_inputs(bridge_adc, encoder, motor)));
}
inline void servo_tick(Servo& servo, hal::ServoHal& hal) {
  servo_tick(servo, hal.bridge_adc, hal.encoder, hal.motor);
}

CommandResult servo_set_mode(Servo& servo, Mode mode);
CommandResult servo_set_position(Servo& servo, const PositionSetpoint& setpoint);
CommandResult servo_set_torque(Servo& servo, float tau_Nm);
CommandResult servo_set_jtf(Servo& servo, bool enabled);
void servo_clear_faults(Servo& servo);
// Re-zeros the torque sensor: the next sensor.autozero_samples samples, taken with the rotor at
// rest, set the offset (eq. 12's beta). Only while disabled (kFaulted otherwise: the servo must
// be off while the sensor is re-zeroed); only with the link unloaded, which the servo cannot
// tell (on a link held by gravity the offset would cancel m g l).
CommandResult servo_start_autozero(Servo& servo);
// Puts a biquad cascade in force as Q directly (e.g. written over CAN): every section must be
// finite and stable (|a2| < 1, |a1| < 1 + a2), and the cascade's gain at most kMaxQPeakGain at
// every frequency up to Nyquist (a log grid); otherwise nothing changes.
inline constexpr double kMaxQPeakGain = 100.0;  // 40 dB: far above any useful JTF filter
// The largest |Q(e^{jwT})| at DC and on a log grid from 1e-4 of Nyquist to Nyquist (96
// points), Inf if any is NaN: what servo_set_q_biquads() bounds by kMaxQPeakGain and
// `jtf design-q` checks its designs against.
inline constexpr int kQGainGridPoints = 96;  // log-spaced: 24 per decade over the 4 decades
double q_peak_gain(const BiquadCascade& q_filter, float rate_Hz);
CommandResult servo_set_q_biquads(Servo& servo, const BiquadCascade& q_filter);

}  // namespace jtf
