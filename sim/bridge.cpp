#include "sim/bridge.hpp"

#include <algorithm>
#include <cmath>

namespace jtf::sim {

std::array<std::array<double, 6>, 4> SensorConfig::default_sensitivity_matrix() {
  // Section 3.1's symmetric form. c16: 3.125e-6 strain per N·m of torsion (about 940 ustrain at
  // the 300 N·m nominal); bending c14 = c15 = c16 / 7 ("seven times higher in torsion");
  // shear and axial force sensitivities small (1e-8 per N).
  const double c16 = 3.125e-6, c14 = c16 / 7.0, c15 = c16 / 7.0;
  const double c11 = 1e-8, c21 = 1.2e-8, c12 = 1e-8, c32 = 1.2e-8, c13 = 0.5e-8;
  return {{{c11, c12, c13, c14, c15, -c16},
           {c21, c12, c13, c14, -c15, c16},
           {c21, c32, c13, -c14, -c15, -c16},
           {c11, c32, c13, -c14, c15, c16}}};
}

Bridge::Bridge(const SensorConfig& config)
    : config_(config), half_scale_(std::ldexp(1.0, config.adc_bits - 1)) {
  const double kappa = 0.5 * config.gauge_factor * config.excitation_V;  // eq. 2
  weights_.setZero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 6; ++j)
      weights_(j) +=
          kappa * config.sign_vector[static_cast<std::size_t>(i)] *
          (1.0 + config.gauge_gain_error[static_cast<std::size_t>(i)]) *
          config.sensitivity_matrix[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
}

double Bridge::output_V(const Wrench& f) const {
  return config_.inamp_gain * weights_.dot(f) + config_.offset_V;
}

double Bridge::torsion_sensitivity_V_per_Nm() const { return config_.inamp_gain * weights_(5); }

std::int32_t Bridge::sample_counts(const Wrench& f, Rng& rng) const {
  return sample_counts(f, rng.gaussian());
}

std::int32_t Bridge::sample_counts(const Wrench& f, double standard_normal) const {
  const double v = output_V(f) + config_.noise_rms_V * standard_normal;
  return adc_counts(v, config_.adc_full_scale_V, half_scale_);
}

std::int32_t adc_counts(double v_V, double full_scale_V, double half_scale) {
  const double counts = std::nearbyint(v_V / full_scale_V * half_scale);
  return static_cast<std::int32_t>(std::clamp(counts, -half_scale, half_scale - 1.0));
}

}  // namespace jtf::sim
