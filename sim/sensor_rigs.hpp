// The sensor test rigs of section 4.2 (host only), producing the rig's data formats so that the
// characterisation tools run on simulated and real data alike.
//   Static test (4.2.1): a lever loads the sensor from zero to full scale and back while a
//   reference load cell gives the applied torque; then a bending moment with no torsion.
//   CSV: t, applied_torque_Nm, applied_bending_Nm, output_V.
//   Dynamic (hammer) test (4.2.2): the sensor held in a bracket with a disk of I_zz = I
//   (I_xx = 0.5 I) flanged on, all gauge pairs but one bypassed so bending shows in the output,
//   a hammer impulse, the output sampled at 3.2 kHz. CSV: t, output_V.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/plant_config.hpp"

namespace jtf::sim {

struct StaticTestConfig {
  double full_scale_Nm = 300.0;  // the nominal torque
  int points = 2000;             // samples over the whole test
  double bending_full_scale_Nm = 300.0;
  double bending_fraction = 0.25;  // share of the points spent on the bending sweep
  // Departures from the linear bridge model that only the static test resolves: a quadratic
  // term (v = s (tau + q tau (tau - FS) / FS), zero at both ends, so the least-squares slope
  // stays s and the largest deviation from the line is q/6 of FS)
  // and hysteresis (the unloading branch above the loading one by h sin(pi tau / FS) of FS).
  double quadratic_fraction = 0.006;    // q: 0.1 % FS non-linearity
  double hysteresis_fraction = 0.0005;  // h: 0.05 % FS
  double load_cell_noise_Nm = 0.01;     // reference load cell
  double duration_s = 100.0;
  std::uint64_t seed = 11;
};

struct StaticTestData {
  std::vector<double> t, applied_torque_Nm, applied_bending_Nm, output_V;
};

StaticTestData run_static_test(const SensorConfig& sensor, const StaticTestConfig& test);

// The disk of the hammer test: a few grams of a thin disk to a tonne-metre squared (the JSON's
// stiffnesses I w^2 stay finite; 1e308 gave inf).
inline constexpr double kMinDiskInertia_kgm2 = 1e-6, kMaxDiskInertia_kgm2 = 1e3;

struct HammerTestConfig {
  double inertia_kgm2 = 0.24;  // I_zz of the disk; I_xx = 0.5 I_zz
  double sample_rate_Hz = 3200.0;
  double duration_s = 1.0;
  double torsion_impulse_Nms = 0.05;  // the hammer's angular impulse about z ...
  double bending_impulse_Nms = 0.03;  // ... and in bending
  double damping_ratio = 0.01;        // structural damping of both modes
  std::uint64_t seed = 12;
};

struct HammerTestData {
  std::vector<double> t, output_V;
};

// Throws std::invalid_argument for an inertia outside [kMinDiskInertia_kgm2,
// kMaxDiskInertia_kgm2], a non-positive rate or duration, or above 1e7 samples.
HammerTestData run_hammer_test(const SensorConfig& sensor, const HammerTestConfig& test);

}  // namespace jtf::sim
