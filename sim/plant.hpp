// The simulated joint: actuator H(s), rotor with bearing friction, the torque sensor as a
// stiff torsional spring-damper, the load (link + payload under gravity) and the dynamometer's
// disturbance torque:
//   tau_M   = H(s) tau_Md                              (actuator, state space)
//   J w_r'  = tau_M - b(w_r) - tau_s                   (rotor, eq. 5 with n = 1)
//   b(w)    = b_v w + F_c w / sqrt(w^2 + v_s^2)        (viscous + Coulomb, smooth at 0)
//   tau_s   = k_z (th_r - th_L) + c_z (w_r - w_L)      (sensor)
//   I_L w_L' = tau_s - m g l sin(th_L) + tau_d         (load)
// The linear part is discretised exactly (matrix exponential, zero-order hold), so the kHz
// sensor mode of a light load is integrated without error; friction's Coulomb part, gravity and
// the disturbance are held over each sub-step of at most max_step_s.
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/anchored_sine.hpp"
#include "sim/bridge.hpp"
#include "sim/disturbance.hpp"
#include "sim/plant_config.hpp"
#include "sim/random.hpp"
#include "sim/state_space.hpp"

namespace jtf::sim {

class Plant {
 public:
  // Validates, and refuses a plant its discretisation cannot integrate (a joint at rest must
  // stay at rest: plant.cpp); throws std::invalid_argument naming the key.
  explicit Plant(const PlantConfig& config);

  void set_motor_command(double tau_Md_Nm) { tau_Md_ = tau_Md_Nm; }
  // Whole sub-steps of at most max_step_s. Inline for the usual call, the same period as the
  // last one in one sub-step (the simulation's hot path); advance_general() otherwise.
  void advance(double dt_s) {
    if (dt_s == advance_dt_ && advance_steps_ == 1) [[likely]]
      step(prepared_h_);
    else
      advance_general(dt_s);
  }

  double time_s() const { return time_s_; }
  double theta_rotor_rad() const { return x_(n_act_); }
  double omega_rotor_rad_s() const { return x_(n_act_ + 1); }
  double theta_load_rad() const { return x_(n_act_ + 2); }
  double omega_load_rad_s() const { return x_(n_act_ + 3); }
  double tau_motor_Nm() const;   // actuator output tau_M
  double tau_sensor_Nm() const;  // elastic torque k_z (th_r - th_L): what the gauges see
  double tau_disturbance_Nm() const { return tau_d_; }

  Wrench sensor_wrench() const;  // f on the sensor: torsion and the link's bending
  const Bridge& bridge() const { return bridge_; }
  // One bridge conversion (with noise): bridge().sample_counts(sensor_wrench(), noise), the
  // noise drawn as Rng::gaussian() draws it from the plant's noise seed. Both sample_adc() and
  // encoder_counts() are fast paths (inline, below; see plant.cpp) that return the same counts.
  std::int32_t sample_adc();
  std::int64_t encoder_counts() const;  // rotor encoder, floor-quantised
  // How many of sample_adc()'s conversions its fast path left to the exact one (tests).
  std::uint64_t adc_exact_conversions() const { return adc_exact_conversions_; }

  // Sets the twist/velocity of the state directly (test rigs: an initial twist, a hammer).
  void set_load_state(double theta_rad, double omega_rad_s);

 private:
  void advance_general(double dt_s);
  void prepare(double h_s);
  void check_rest_is_kept(int rotor_angle, int load_angle) const;
  void step(double h_s);
  void prepare_adc();
  void anchor_adc(double theta_rad);
  void refill_noise();
  std::int32_t sample_adc_exactly(std::size_t noise_index);
  std::int64_t encoder_counts_exactly() const;
  // The nearest integer to y, if every value within `margin` of y rounds to it too (y is more
  // than `margin` from a half-integer); false otherwise (and for NaN or |y| >= 2^51).
  static bool nearest_integer_if_clear(double y, double margin, std::int64_t& nearest);

  PlantConfig config_;
  StateSpace actuator_;
  int n_act_ = 0;
  Eigen::MatrixXd A_, B_;  // continuous linear part; inputs [tau_Md, rotor torque, load torque]
  Discrete discrete_;
  int state_size() const { return n_act_ + 4; }                // the actuator, rotor and load
  int zoh_rows() const { return (state_size() + 3) / 4 * 4; }  // rounded up to whole vectors
  std::vector<double> zoh_ad_, zoh_bd_;  // Ad, Bd padded to zoh_rows() rows (zoh_update)
  double prepared_h_ = -1.0;
  double advance_dt_ = -1.0;  // the last advance() period and its number of sub-steps
  int advance_steps_ = 0;
  Eigen::VectorXd x_, x_next_;  // zoh_rows() long: the state, then zeros
  double tau_Md_ = 0.0, tau_d_ = 0.0, time_s_ = 0.0;
  Bridge bridge_;
  Disturbance disturbance_;
  Rng noise_rng_;

  // Constants of every step and conversion, computed once (by the same expressions).
  double gravity_lever_ = 0.0;           // m g l
  AnchoredSine gravity_sine_;            // sin(theta_L), anchored near the last one
  double coulomb_vs2_ = 0.0;             // v_s^2
  double counts_per_rev_ = 0.0;          // encoder counts per revolution, as a double
  double encoder_counts_per_rad_ = 0.0;  // counts_per_rev / (2 pi)

  // The ADC's fast path (plant.cpp): the noise drawn ahead in batches of Box-Muller pairs, with
  // their uniforms (for the exact deviate when needed) and estimates in counts.
  static constexpr std::size_t kNoisePairs = 32;
  std::array<double, kNoisePairs> noise_u_radius_{}, noise_u_angle_{};
  std::array<double, 2 * kNoisePairs> noise_counts_{};
  std::size_t noise_next_ = 2 * kNoisePairs;
  std::uint64_t adc_exact_conversions_ = 0;
  struct AdcFastPath {
    double counts_per_V = 0.0;                  // 2^(adc_bits-1) / adc_full_scale_V
    double counts_per_bridge_V = 0.0;           // counts_per_V * inamp_gain
    double counts_per_twist = 0.0;              // counts per rad of th_r - th_L (torsion)
    double noise_counts = 0.0;                  // counts per unit deviate of the noise
    double trig_sin_V = 0.0, trig_cos_V = 0.0;  // V (before the in-amp) per sin th_r, cos th_r
    double anchor_rad = 0.0;     // th_r at which the bending/shear terms are expanded
    double anchor_counts = 0.0;  // offset + bending/shear terms at the anchor, in counts
    double slope_counts = 0.0;   // their derivative there, counts/rad
    double e2 = 0.0, e1 = 0.0, e0 = 0.0, e_torsion = 0.0;  // error bound (plant.cpp)
    double reanchor_rad = 0.0;  // re-anchor when th_r is farther than this from the anchor
    std::int64_t min_counts = 0, max_counts = 0;  // the rails: -2^(adc_bits-1), 2^(adc_bits-1)-1
  } adc_;
};

inline bool Plant::nearest_integer_if_clear(double y, double margin, std::int64_t& nearest) {
  // For |y| < 2^51, y + 1.5 2^52 lies in [2^52, 2^53), where the doubles are the integers: the
  // sum is y rounded to an integer by the current rounding (to nearest, as the conversion
  // instruction rounds), its bits are that integer plus the bits of 1.5 2^52, and subtracting
  // 1.5 2^52 back is exact. No round trip through the integer registers before the check.
  if (!(std::fabs(y) < 0x1p51)) return false;
  constexpr double kShift = 0x1.8p52;
  const double shifted = y + kShift;
  nearest = std::bit_cast<std::int64_t>(shifted) - std::bit_cast<std::int64_t>(kShift);
  return std::fabs(y - (shifted - kShift)) < 0.5 - margin;
}

inline std::int32_t Plant::sample_adc() {
  if (noise_next_ == 2 * kNoisePairs) refill_noise();
  const std::size_t k = noise_next_++;
  const double th = theta_rotor_rad(), d = th - adc_.anchor_rad, abs_d = std::fabs(d);
  const double torsion = adc_.counts_per_twist * (th - theta_load_rad());
  const double y = (torsion + adc_.slope_counts * d) + (adc_.anchor_counts + noise_counts_[k]);
  const double margin =
      (adc_.e2 * abs_d + adc_.e1) * abs_d + adc_.e_torsion * std::fabs(torsion) + adc_.e0;
  std::int64_t r;
  if (!nearest_integer_if_clear(y, margin, r)) [[unlikely]]
    return sample_adc_exactly(k);
  if (!(abs_d <= adc_.reanchor_rad)) [[unlikely]]
    anchor_adc(th);
  return static_cast<std::int32_t>(std::clamp(r, adc_.min_counts, adc_.max_counts));
}

inline std::int64_t Plant::encoder_counts() const {
  // floor(th / (2 pi) * cpr) as th * (cpr / (2 pi)): the two differ by a few ulps (margin
  // 2^-45 relative), so the floor is the same unless the product lies that close to an integer.
  const double y = theta_rotor_rad() * encoder_counts_per_rad_;
  std::int64_t r;  // floor(y) = nearest(y - 1/2) when y is clear of the integers
  if (!nearest_integer_if_clear(y - 0.5, 0x1p-45 * (std::fabs(y) + 1.0), r)) [[unlikely]]
    return encoder_counts_exactly();
  return r;
}

}  // namespace jtf::sim
