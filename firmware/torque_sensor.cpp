#include "firmware/torque_sensor.hpp"

#include <cmath>

#include "firmware/faults.hpp"

namespace jtf {

void torque_sensor_start(const TorqueSensorConfig& config, TorqueSensorState& state) {
  state = TorqueSensorState{};
  state.sensor_offset_Nm = config.sensor_offset_Nm;
  state.autozero_remaining = config.autozero_samples;
}

FaultBits torque_sensor_update(const TorqueSensorConfig& config, float rate_Hz,
                               TorqueSensorState& state, std::int32_t adc_counts) {
  FaultBits faults = 0;

  // A conversion at either rail means an open bridge or a saturated amplifier: the value is
  // not a measurement.
  const std::int32_t half_scale = std::int32_t{1} << (config.adc_bits - 1);
  if (adc_counts >= half_scale - 1 || adc_counts <= -half_scale) faults |= bit(Fault::kAdcRail);

  // counts -> volts: the bipolar ADC spans +/- adc_full_scale_V.
  const float volts_per_count = config.adc_full_scale_V / static_cast<float>(half_scale);
  state.tau_sensor_V = static_cast<float>(adc_counts) * volts_per_count;

  if (state.autozero_remaining > 0) {
    state.autozero_sum_V += state.tau_sensor_V;
    if (--state.autozero_remaining == 0) {
      const float mean_V = state.autozero_sum_V / static_cast<float>(config.autozero_samples);
      state.sensor_offset_Nm = -config.sensor_gain_Nm_per_V * mean_V;
      state.have_previous = false;  // the offset step is not a torque step
    }
  }

  // eq. 12: tau_J = alpha tau_S + beta.
  const float previous_Nm = state.tau_joint_Nm;
  state.tau_joint_Nm = config.sensor_gain_Nm_per_V * state.tau_sensor_V + state.sensor_offset_Nm;

  if (std::fabs(state.tau_joint_Nm) > config.overload_Nm) faults |= bit(Fault::kOverload);
  if (state.have_previous &&
      std::fabs(state.tau_joint_Nm - previous_Nm) * rate_Hz > config.max_rate_Nm_per_s)
    faults |= bit(Fault::kTorqueRate);
  state.have_previous = true;
  return faults;
}

}  // namespace jtf
