// The torque sensor's electronics: strain gauges with a sensitivity matrix C (eq. 1) wired as
// half-bridges with sign vector t, so v_bridge = kappa t^T diag(1 + e) C f with
// kappa = 0.5 GF v_ex (eq. 2) and e the per-gauge gain errors; then the in-amp, offset, noise
// and a bipolar ADC.
#pragma once
#include <Eigen/Dense>
#include <cstdint>

#include "sim/plant_config.hpp"
#include "sim/random.hpp"

namespace jtf::sim {

using Wrench = Eigen::Matrix<double, 6, 1>;  // f = [fx fy fz mx my mz] on the sensor

// One bipolar ADC conversion of the voltage v (no noise added): v / full_scale_V of half_scale
// (2^(adc_bits - 1)) counts, rounded to the nearest, clipped to the rails [-half_scale,
// half_scale - 1]. Bridge::sample_counts and the arm's devices (hal/sim/arm_hal.hpp) convert so.
std::int32_t adc_counts(double v_V, double full_scale_V, double half_scale);

class Bridge {
 public:
  explicit Bridge(const SensorConfig& config);

  // w = t^T diag(1 + e) C (eq. 2 with gauge errors): bridge volts per unit of each load
  // component, before the in-amp.
  const Eigen::Matrix<double, 1, 6>& weights_V() const { return weights_; }

  // Sensor output (in-amp output, V) for the wrench f, without noise.
  double output_V(const Wrench& f) const;

  // Sensitivity to torsion, V/(N·m), and bending cross-sensitivity (mx, my) in % of it.
  double torsion_sensitivity_V_per_Nm() const;

  // One ADC conversion of output_V(f) + noise: rounded, clipped to the rails.
  std::int32_t sample_counts(const Wrench& f, Rng& rng) const;
  // The same with the noise's standard normal deviate given (drawn beforehand, as
  // rng.gaussian() would draw it).
  std::int32_t sample_counts(const Wrench& f, double standard_normal) const;

 private:
  SensorConfig config_;
  Eigen::Matrix<double, 1, 6> weights_;
  double half_scale_ = 0.0;  // 2^(adc_bits - 1)
};

}  // namespace jtf::sim
