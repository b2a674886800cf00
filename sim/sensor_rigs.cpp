#include "sim/sensor_rigs.hpp"

#include <cmath>
#include <stdexcept>

#include "common/constants.hpp"
#include "sim/bridge.hpp"
#include "sim/random.hpp"

namespace jtf::sim {
namespace {

// Triangle 0 -> 1 -> 0 over u in [0, 1]; `rising` tells the branch.
double triangle(double u, bool& rising) {
  rising = u < 0.5;
  return rising ? 2.0 * u : 2.0 - 2.0 * u;
}

}  // namespace

StaticTestData run_static_test(const SensorConfig& sensor, const StaticTestConfig& test) {
  if (!(test.full_scale_Nm > 0.0) || test.points < 10 || !(test.duration_s > 0.0) ||
      !(test.bending_fraction > 0.0 && test.bending_fraction < 1.0))
    throw std::invalid_argument("static test: full scale, points, duration, bending fraction");
  const Bridge bridge(sensor);
  Rng rng(test.seed);
  const double s = bridge.torsion_sensitivity_V_per_Nm();
  const int n_bending = static_cast<int>(test.points * test.bending_fraction);
  const int n_torsion = test.points - n_bending;
  StaticTestData d;
  for (int i = 0; i < test.points; ++i) {
    const double t = test.duration_s * i / (test.points - 1);
    Wrench f = Wrench::Zero();
    double extra_V = 0.0;
    if (i < n_torsion) {  // lever: torsion 0 -> FS -> 0
      bool rising = true;
      const double x = triangle(static_cast<double>(i) / (n_torsion - 1), rising);
      const double tau = x * test.full_scale_Nm;
      f(5) = tau;
      extra_V =
          s * (test.quadratic_fraction * tau * (tau - test.full_scale_Nm) / test.full_scale_Nm +
               (rising ? 0.0 : test.hysteresis_fraction * test.full_scale_Nm * std::sin(kPi * x)));
    } else {  // bending about x (perpendicular to a wing): 0 -> FS -> 0, no torsion
      bool rising = true;
      const double x =
          triangle(static_cast<double>(i - n_torsion) / std::max(1, n_bending - 1), rising);
      f(3) = x * test.bending_full_scale_Nm;
    }
    d.t.push_back(t);
    d.applied_torque_Nm.push_back(f(5) + test.load_cell_noise_Nm * rng.gaussian());
    d.applied_bending_Nm.push_back(f(3));
    d.output_V.push_back(bridge.output_V(f) + extra_V + sensor.noise_rms_V * rng.gaussian());
  }
  return d;
}

HammerTestData run_hammer_test(const SensorConfig& sensor, const HammerTestConfig& test) {
  if (!(test.inertia_kgm2 >= kMinDiskInertia_kgm2 && test.inertia_kgm2 <= kMaxDiskInertia_kgm2))
    throw std::invalid_argument("--inertia: must be in [1e-6, 1000] kg·m²");
  if (!(test.sample_rate_Hz > 0.0) || !(test.duration_s > 0.0) ||
      !(test.sample_rate_Hz * test.duration_s <= 1e7))
    throw std::invalid_argument("hammer test: rate and duration must be > 0, at most 1e7 samples");
  // One gauge pair (gauges 1 and 2) left in the bridge: torsion reads 2 c16 and bending about
  // the wing's axis reads through the pair's imbalance of c15 (section 4.2.2).
  SensorConfig one_pair = sensor;
  one_pair.gauge_gain_error = {sensor.gauge_gain_error[0], sensor.gauge_gain_error[1], -1.0, -1.0};
  const Bridge bridge(one_pair);
  Rng rng(test.seed);
  // Two modes, each an impulse response th(t) = (impulse / I) e^(-zeta w t) sin(w_d t) / w_d.
  struct Mode {
    double inertia, stiffness, impulse;
  };
  const Mode torsion{test.inertia_kgm2, sensor.stiffness_Nm_per_rad, test.torsion_impulse_Nms};
  const Mode bending{0.5 * test.inertia_kgm2, sensor.bending_stiffness_Nm_per_rad,
                     test.bending_impulse_Nms};
  const auto twist = [&](const Mode& m, double t) {
    const double w = std::sqrt(m.stiffness / m.inertia);
    const double wd = w * std::sqrt(1.0 - test.damping_ratio * test.damping_ratio);
    return m.impulse / m.inertia * std::exp(-test.damping_ratio * w * t) * std::sin(wd * t) / wd;
  };
  HammerTestData d;
  const int n = static_cast<int>(std::lround(test.duration_s * test.sample_rate_Hz));
  for (int i = 0; i < n; ++i) {
    const double t = i / test.sample_rate_Hz;
    Wrench f = Wrench::Zero();
    f(5) = torsion.stiffness * twist(torsion, t);
    f(4) = bending.stiffness * twist(bending, t);  // bending about the axis the pair sees
    d.t.push_back(t);
    d.output_V.push_back(bridge.output_V(f) + sensor.noise_rms_V * rng.gaussian());
  }
  return d;
}

}  // namespace jtf::sim
