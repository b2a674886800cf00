// Torque sensor processing: bridge ADC counts -> sensor output tau_S (V) -> joint torque
// tau_J = alpha tau_S + beta (eq. 12), the start-up auto-zero of beta, and the sensor faults.
#pragma once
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

inline bool torque_sensor_zeroed(const TorqueSensorState& state) {
  return state.autozero_remaining == 0;
}

// One ADC sample. Updates tau_S, tau_J and returns the fault bits it detected this sample
// (Fault::kAdcRail, kOverload, kTorqueRate bits; 0 when healthy).
FaultBits torque_sensor_update(const TorqueSensorConfig& config, float rate_Hz,
                               TorqueSensorState& state, std::int32_t adc_counts);

}  // namespace jtf
