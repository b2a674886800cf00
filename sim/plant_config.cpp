#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/plant_config.hpp"
#include "sim/state_space.hpp"

namespace jtf::sim {
namespace {

constexpr std::size_t kMaxActuatorOrder = 8;

void require(bool ok, const std::string& key, const char* why) {
  if (!ok) throw std::invalid_argument(key + ": " + why);
}
bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }
bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0.0; }

void check_polynomial(const std::vector<double>& p, const std::string& key) {
  require(!p.empty(), key, "must have at least one coefficient");
  require(p.size() <= kMaxActuatorOrder + 1, key,
          "order above 8 (the sim's actuator; a degree-3000 polynomial hung the realisation)");
  for (double v : p) require(std::isfinite(v), key, "coefficients must be finite");
}

}  // namespace

void validate(const PlantConfig& c) {
  check_polynomial(c.actuator.num, "actuator.num");
  check_polynomial(c.actuator.den, "actuator.den");
  require(c.actuator.num.size() <= c.actuator.den.size(), "actuator",
          "H(s) must be proper (num no longer than den)");
  require(is_hurwitz(c.actuator.den), "actuator.den", "H(s) must be stable (all poles Re < 0)");
  require(finite_positive(c.rotor.inertia_kgm2), "rotor.inertia_kgm2", "must be > 0");
  require(finite_nonnegative(c.rotor.viscous_Nms_per_rad), "rotor.viscous_Nms_per_rad",
          "must be >= 0");
  require(finite_nonnegative(c.rotor.coulomb_Nm), "rotor.coulomb_Nm", "must be >= 0");
  require(finite_positive(c.rotor.coulomb_velocity_rad_s), "rotor.coulomb_velocity_rad_s",
          "must be > 0");
  const SensorConfig& s = c.sensor;
  require(finite_positive(s.stiffness_Nm_per_rad), "sensor.stiffness_Nm_per_rad", "must be > 0");
  require(finite_nonnegative(s.damping_Nms_per_rad), "sensor.damping_Nms_per_rad", "must be >= 0");
  require(finite_positive(s.bending_stiffness_Nm_per_rad), "sensor.bending_stiffness_Nm_per_rad",
          "must be > 0");
  for (const auto& row : s.sensitivity_matrix)
    for (double v : row) require(std::isfinite(v), "sensor.sensitivity_matrix", "must be finite");
  for (double v : s.sign_vector)
    require(v == 1.0 || v == -1.0, "sensor.sign_vector", "entries must be +1 or -1");
  for (double v : s.gauge_gain_error)
    require(std::isfinite(v) && std::fabs(v) < 0.5, "sensor.gauge_gain_error",
            "entries must be finite and within +/-0.5");
  require(finite_positive(s.gauge_factor), "sensor.gauge_factor", "must be > 0");
  require(finite_positive(s.excitation_V), "sensor.excitation_V", "must be > 0");
  require(std::isfinite(s.inamp_gain) && s.inamp_gain != 0.0, "sensor.inamp_gain",
          "must be finite and nonzero");
  require(std::isfinite(s.offset_V), "sensor.offset_V", "must be finite");
  require(finite_nonnegative(s.noise_rms_V), "sensor.noise_rms_V", "must be >= 0");
  require(s.adc_bits >= 8 && s.adc_bits <= 24, "sensor.adc_bits", "must be 8..24");
  require(finite_positive(s.adc_full_scale_V), "sensor.adc_full_scale_V", "must be > 0");
  require(finite_positive(c.load.inertia_kgm2), "load.inertia_kgm2", "must be > 0");
  require(finite_nonnegative(c.load.mass_kg), "load.mass_kg", "must be >= 0");
  require(std::isfinite(c.load.com_m), "load.com_m", "must be finite");
  require(std::isfinite(c.load.axial_offset_m), "load.axial_offset_m", "must be finite");
  // About the joint axis the link's inertia is at least that of its mass at its centre of mass
  // (parallel-axis theorem, a point mass: m l^2); less is no physical link.
  require(c.load.inertia_kgm2 >= c.load.mass_kg * c.load.com_m * c.load.com_m, "load.inertia_kgm2",
          "must be >= mass_kg * com_m^2 (a link's inertia about the axis is at least m l^2)");
  // The step before what is checked against it.
  // Below 1 us the sim would crawl (1e-12 s hung it: 1e8 sub-steps per 10 kHz tick), above 10 ms
  // the held nonlinear torques are too coarse.
  require(std::isfinite(c.max_step_s) && c.max_step_s >= 1e-6 && c.max_step_s <= 1e-2,
          "sim.max_step_s", "must be in [1e-6, 0.01] s");
  const DisturbanceConfig& d = c.disturbance;
  require(finite_nonnegative(d.rms_Nm), "disturbance.rms_Nm", "must be >= 0");
  require(finite_positive(d.bandwidth_Hz) && d.bandwidth_Hz < 0.25 / c.max_step_s,
          "disturbance.bandwidth_Hz", "must be > 0 and well below the plant step rate");
  require(std::isfinite(d.amplitude_Nm), "disturbance.amplitude_Nm", "must be finite");
  require(finite_nonnegative(d.frequency_rad_s), "disturbance.frequency_rad_s", "must be >= 0");
  require(finite_nonnegative(d.start_s), "disturbance.start_s", "must be >= 0");
  require(c.encoder_counts_per_rev >= 4, "encoder.counts_per_rev", "must be >= 4");
  require(std::isfinite(c.gravity_m_s2), "gravity_m_s2", "must be finite");
  require(std::isfinite(c.initial_theta_rad), "initial_theta_rad", "must be finite");
}

}  // namespace jtf::sim
