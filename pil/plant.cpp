#include "pil/plant.hpp"

#include <cmath>

#include "common/constants.hpp"
#include "common/portable_math.hpp"

namespace jtf::pil {
namespace {

constexpr int kAugmented = Plant::kStates + Plant::kInputs;
using Square = double[kAugmented][kAugmented];

void multiply(const Square& a, const Square& b, Square& out) {
  for (int i = 0; i < kAugmented; ++i)
    for (int j = 0; j < kAugmented; ++j) {
      double sum = 0.0;
      for (int k = 0; k < kAugmented; ++k) sum += a[i][k] * b[k][j];
      out[i][j] = sum;
    }
}

// exp(M) by scaling and squaring: M / 2^s with norm <= 1/2, Taylor to degree 18 (truncation
// below 0.5^19 / 19! ~ 2e-23 relative), then s squarings.
void exponential(const Square& m, Square& out) {
  double norm = 0.0;  // max row sum
  for (const auto& row : m) {
    double sum = 0.0;
    for (double v : row) sum += std::fabs(v);
    norm = std::fmax(norm, sum);
  }
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.5 && squarings < 64) {  // bounded: 2^-64 covers any finite norm here
    scale *= 0.5;
    ++squarings;
  }
  Square term = {}, sum = {}, next = {};
  for (int i = 0; i < kAugmented; ++i) {
    term[i][i] = 1.0;
    sum[i][i] = 1.0;
  }
  for (int degree = 1; degree <= 18; ++degree) {  // term <- term (M scale) / degree
    for (int i = 0; i < kAugmented; ++i)
      for (int j = 0; j < kAugmented; ++j) {
        double v = 0.0;
        for (int k = 0; k < kAugmented; ++k) v += term[i][k] * (m[k][j] * scale);
        next[i][j] = v / degree;
      }
    for (int i = 0; i < kAugmented; ++i)
      for (int j = 0; j < kAugmented; ++j) {
        term[i][j] = next[i][j];
        sum[i][j] += term[i][j];
      }
  }
  for (int s = 0; s < squarings; ++s) {
    multiply(sum, sum, next);
    for (int i = 0; i < kAugmented; ++i)
      for (int j = 0; j < kAugmented; ++j) sum[i][j] = next[i][j];
  }
  for (int i = 0; i < kAugmented; ++i)
    for (int j = 0; j < kAugmented; ++j) out[i][j] = sum[i][j];
}

}  // namespace

Plant::Plant(const PlantConfig& config, double h_s)
    : config_(config), rng_state_(config.noise_seed != 0 ? config.noise_seed : 1) {
  const PlantConfig& c = config;
  const double J = c.rotor_inertia_kgm2, I = c.load_inertia_kgm2;
  const double k = c.sensor_stiffness_Nm_per_rad, d = c.sensor_damping_Nms_per_rad;
  const double b = c.rotor_viscous_Nms_per_rad;
  const double a0 = c.actuator_den[0];
  // [A B; 0 0] h, states x_a1, x_a2 (x_a1' = x_a2), th_r, w_r, th_L, w_L.
  Square m = {};
  m[0][1] = 1.0;
  m[1][0] = -c.actuator_den[2] / a0;
  m[1][1] = -c.actuator_den[1] / a0;
  m[1][6] = 1.0 / a0;  // tau_Md
  m[2][3] = 1.0;
  m[3][0] = c.actuator_num[1] / J;  // tau_M = n0 x_a1 + n1 x_a2
  m[3][1] = c.actuator_num[0] / J;
  m[3][2] = -k / J;
  m[3][3] = -(b + d) / J;
  m[3][4] = k / J;
  m[3][5] = d / J;
  m[3][7] = 1.0 / J;  // rotor torque (Coulomb)
  m[4][5] = 1.0;
  m[5][2] = k / I;
  m[5][3] = d / I;
  m[5][4] = -k / I;
  m[5][5] = -d / I;
  m[5][8] = 1.0 / I;  // load torque (gravity)
  for (auto& row : m)
    for (double& v : row) v *= h_s;
  Square e = {};
  exponential(m, e);
  for (int i = 0; i < kStates; ++i) {
    for (int j = 0; j < kStates; ++j) ad_[i][j] = e[i][j];
    for (int j = 0; j < kInputs; ++j) bd_[i][j] = e[i][kStates + j];
  }
}

void Plant::step() {
  const double w = x_[3], vs = config_.rotor_coulomb_velocity_rad_s;
  const double rotor_torque = -(config_.rotor_coulomb_Nm * w / std::sqrt(w * w + vs * vs));
  const double gravity =
      config_.load_mass_kg * config_.gravity_m_s2 * config_.load_com_m * portable::sin(x_[4]);
  const double u[kInputs] = {tau_Md_, rotor_torque, -gravity};
  double next[kStates];
  for (int i = 0; i < kStates; ++i) {
    double sum = 0.0;
    for (int j = 0; j < kStates; ++j) sum += ad_[i][j] * x_[j];
    for (int j = 0; j < kInputs; ++j) sum += bd_[i][j] * u[j];
    next[i] = sum;
  }
  for (int i = 0; i < kStates; ++i) x_[i] = next[i];
}

double Plant::tau_sensor_Nm() const {
  return config_.sensor_stiffness_Nm_per_rad * (x_[2] - x_[4]);
}

double Plant::uniform() {  // xorshift64* (Vigna), the top 53 bits
  rng_state_ ^= rng_state_ >> 12;
  rng_state_ ^= rng_state_ << 25;
  rng_state_ ^= rng_state_ >> 27;
  const std::uint64_t r = rng_state_ * 0x2545F4914F6CDD1Dull;
  return static_cast<double>(r >> 11) * 0x1p-53;
}

std::int32_t Plant::sample_adc() {
  // The sum of four uniforms has variance 4/12: scaled by sqrt(3) it has unit variance.
  const double deviate = (uniform() + uniform() + uniform() + uniform() - 2.0) * std::sqrt(3.0);
  const double volts =
      config_.sensor_V_per_Nm * tau_sensor_Nm() + config_.offset_V + config_.noise_rms_V * deviate;
  const double half_scale = std::ldexp(1.0, config_.adc_bits - 1);
  const double counts = std::nearbyint(volts / config_.adc_full_scale_V * half_scale);
  return static_cast<std::int32_t>(std::fmin(std::fmax(counts, -half_scale), half_scale - 1.0));
}

std::int64_t Plant::encoder_counts() const {
  return static_cast<std::int64_t>(
      std::floor(x_[2] / kTwoPi * static_cast<double>(config_.encoder_counts_per_rev)));
}

}  // namespace jtf::pil
