// Torque sensor processing: bridge ADC counts -> sensor output tau_S (V) -> joint torque
// tau_J = alpha tau_S + beta (eq. 12), the start-up auto-zero of beta, and the sensor faults.
#pragma once
#include <cmath>
#include <cstdint>

#include "firmware/config.hpp"
#include "firmware/faults.hpp"

namespace jtf {

struct TorqueSensorState {
  float tau_sensor_V = 0.0f;      // tau_S: the raw (uncalibrated) sensor output
  float tau_joint_Nm = 0.0f;      // tau_J: calibrated joint torque
  float sensor_offset_Nm = 0.0f;  // beta in force (auto-zero result or configured)
  int autozero_remaining = 0;     // samples still to average; 0 when zeroed
  float autozero_sum_V = 0.0f;
  bool have_previous = false;  // tau_J of the previous tick is valid (for the rate check)
};

// Starts (or restarts) the auto-zero: the next config.autozero_samples samples are averaged
// and beta = -alpha * mean(tau_S), so that tau_J reads zero there. With 0 samples the
// configured offset is used as it is.
void torque_sensor_start(const TorqueSensorConfig& config, TorqueSensorState& state);

// One auto-zero sample (state.tau_sensor_V): accumulates it and, after the last, sets beta.
void torque_sensor_accumulate(const TorqueSensorConfig& config, TorqueSensorState& state);

inline bool torque_sensor_zeroed(const TorqueSensorState& state) {
  return state.autozero_remaining == 0;
}

// The ADC's scale, from the configuration alone: computed once when a configuration is put in
// force (by the expressions a sample would evaluate: the same bits), not every sample.
struct TorqueSensorScale {
  std::int32_t half_scale = 1;   // 2^(adc_bits - 1): the bipolar ADC's full scale in counts
  float volts_per_count = 0.0f;  // adc_full_scale_V / half_scale
};
TorqueSensorScale torque_sensor_scale(const TorqueSensorConfig& config);

// One ADC sample. Updates tau_S, tau_J and returns the fault bits it detected this sample
// (Fault::kAdcRail, kOverload, kTorqueRate bits; 0 when healthy). `scale` is
// torque_sensor_scale(config). Inline: a step of the servo tick (servo_tick.cpp).
inline FaultBits torque_sensor_update(const TorqueSensorConfig& config,
                                      const TorqueSensorScale& scale, float rate_Hz,
                                      TorqueSensorState& state, std::int32_t adc_counts) {
  FaultBits faults = 0;

  // A conversion at either rail means an open bridge or a saturated amplifier: the value is
  // not a measurement.
  if (adc_counts >= scale.half_scale - 1 || adc_counts <= -scale.half_scale)
    faults |= bit(Fault::kAdcRail);

  // counts -> volts: the bipolar ADC spans +/- adc_full_scale_V.
  state.tau_sensor_V = static_cast<float>(adc_counts) * scale.volts_per_count;

  if (state.autozero_remaining > 0) [[unlikely]]
    torque_sensor_accumulate(config, state);

  // eq. 12: tau_J = alpha tau_S + beta.
  const float previous_Nm = state.tau_joint_Nm;
  const float tau_joint_Nm =
      config.sensor_gain_Nm_per_V * state.tau_sensor_V + state.sensor_offset_Nm;
  state.tau_joint_Nm = tau_joint_Nm;

  if (std::fabs(tau_joint_Nm) > config.overload_Nm) faults |= bit(Fault::kOverload);
  if (state.have_previous &&
      std::fabs(tau_joint_Nm - previous_Nm) * rate_Hz > config.max_rate_Nm_per_s)
    faults |= bit(Fault::kTorqueRate);
  state.have_previous = true;
  return faults;
}

}  // namespace jtf
