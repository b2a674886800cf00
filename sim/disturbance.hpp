// The external disturbance torque on the load side: the chapter's hydraulic dynamometer.
// kRandom: white Gaussian noise through a 2nd-order Butterworth low-pass at bandwidth_Hz,
// scaled so that the stationary RMS is rms_Nm. kSine: amplitude sin(w t).
#pragma once
#include "sim/plant_config.hpp"
#include "sim/random.hpp"

namespace jtf::sim {

class Disturbance {
 public:
  Disturbance(const DisturbanceConfig& config, double step_s);
  // Torque over the step that starts at time t_s (call once per plant step, in order).
  double next(double t_s) {
    return config_.kind == DisturbanceKind::kNone ? 0.0 : next_active(t_s);  // inline: no call
  }

 private:
  double next_active(double t_s);

  DisturbanceConfig config_;
  Rng rng_;
  // Discrete 2nd-order low-pass (Tustin at the plant step), direct form II transposed.
  double b0_ = 0, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0, s1_ = 0, s2_ = 0;
  double noise_scale_ = 0;  // white-noise standard deviation giving rms_Nm at the output
};

}  // namespace jtf::sim
