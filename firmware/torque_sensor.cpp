#include "firmware/torque_sensor.hpp"

namespace jtf {

void torque_sensor_start(const TorqueSensorConfig& config, TorqueSensorState& state) {
  state = TorqueSensorState{};
  state.sensor_offset_Nm = config.sensor_offset_Nm;
  state.autozero_remaining = config.autozero_samples;
}

TorqueSensorScale torque_sensor_scale(const TorqueSensorConfig& config) {
  TorqueSensorScale scale;
  scale.half_scale = std::int32_t{1} << (config.adc_bits - 1);
  scale.volts_per_count = config.adc_full_scale_V / static_cast<float>(scale.half_scale);
  return scale;
}

void torque_sensor_accumulate(const TorqueSensorConfig& config, TorqueSensorState& state) {
  state.autozero_sum_V += state.tau_sensor_V;
  if (--state.autozero_remaining == 0) {
    const float mean_V = state.autozero_sum_V / static_cast<float>(config.autozero_samples);
    state.sensor_offset_Nm = -config.sensor_gain_Nm_per_V * mean_V;
    state.have_previous = false;  // the offset step is not a torque step
  }
}

}  // namespace jtf
