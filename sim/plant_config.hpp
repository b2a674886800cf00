// Configuration of the simulated joint (host side, double precision, SI units). Defaults are
// the chapter's rig: the identified actuator H(s), the hexaform sensor (k_z = 2.4e5 N·m/rad,
// 30 mV/N·m, 0.6 % bending cross-sensitivity) and the 7.2 kg link.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace jtf::sim {

struct ActuatorConfig {
  // H(s) = tau_M / tau_Md, highest power first. The chapter prints s^2 - 35.59 s + 604, which
  // is unstable; the stable reading is used (see docs/model.md).
  std::vector<double> num{-5.014, 578.0};
  std::vector<double> den{1.0, 35.59, 604.0};
};

struct RotorConfig {
  double inertia_kgm2 = 1.0;             // direct-drive rotor
  double viscous_Nms_per_rad = 8.0;      // bearing friction b(theta'): viscous part
  double coulomb_Nm = 0.1;               // Coulomb part, smoothed: F_c w / sqrt(w^2 + v_s^2)
  double coulomb_velocity_rad_s = 0.01;  // v_s
  bool clamped = false;                  // rotor held in a bracket (sensor test rigs)
};

struct SensorConfig {
  double stiffness_Nm_per_rad = 2.4e5;          // k_z, measured (the FEM gave 2.7e5)
  double damping_Nms_per_rad = 5.0;             // structural damping
  double bending_stiffness_Nm_per_rad = 4.8e6;  // k_x (used by the hammer test rig)
  // Sensitivity matrix C (eq. 1): strain of gauge i per unit of f = [fx fy fz mx my mz]
  // (1/N, 1/(N·m)), in the symmetric form of section 3.1 with c16 the torsion sensitivity.
  std::array<std::array<double, 6>, 4> sensitivity_matrix = default_sensitivity_matrix();
  std::array<double, 4> sign_vector{-1.0, 1.0, -1.0, 1.0};               // t of eq. 2
  std::array<double, 4> gauge_gain_error{-0.042, 0.042, 0.042, -0.042};  // gauge factor spread
  double gauge_factor = 2.0;
  double excitation_V = 8.0;
  double inamp_gain = 300.0;        // gives 30 mV/N·m with the default C
  double offset_V = 0.015;          // output offset (removed by the firmware's auto-zero)
  double noise_rms_V = 0.3e-3;      // white noise at the ADC input
  int adc_bits = 16;                // bipolar ADC
  double adc_full_scale_V = 20.48;  // +/- span

  static std::array<std::array<double, 6>, 4> default_sensitivity_matrix();
};

struct LoadConfig {
  double inertia_kgm2 = 0.6;     // about the joint axis (link + payload)
  double mass_kg = 7.2;          // gravity torque m g l sin(theta_L)
  double com_m = 0.25;           // l: distance of the centre of mass from the axis
  double axial_offset_m = 0.05;  // lever of the weight about the sensor centre (bending)
};

enum class DisturbanceKind : std::uint8_t { kNone, kRandom, kSine };

struct DisturbanceConfig {
  DisturbanceKind kind = DisturbanceKind::kNone;
  double rms_Nm = 10.0;       // kRandom: band-limited Gaussian torque
  double bandwidth_Hz = 2.0;  //          2nd-order Butterworth low-pass
  std::uint64_t seed = 1;
  double amplitude_Nm = 10.0;  // kSine
  double frequency_rad_s = 1.0;
  double start_s = 0.0;  // zero before this time
};

struct PlantConfig {
  ActuatorConfig actuator;
  RotorConfig rotor;
  SensorConfig sensor;
  LoadConfig load;
  DisturbanceConfig disturbance;
  std::int64_t encoder_counts_per_rev = 1 << 20;
  double gravity_m_s2 = 9.81;
  double max_step_s = 1.0e-4;  // the plant sub-steps at most this long
  std::uint64_t noise_seed = 7;
  double initial_theta_rad = 0.0;  // rotor and load start at rest here
};

// Throws std::invalid_argument naming the bad key (e.g. "rotor.inertia_kgm2: must be > 0").
void validate(const PlantConfig& config);

}  // namespace jtf::sim
