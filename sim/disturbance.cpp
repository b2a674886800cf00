#include "sim/disturbance.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/KroneckerProduct>

#include "common/constants.hpp"

namespace jtf::sim {

Disturbance::Disturbance(const DisturbanceConfig& config, double step_s)
    : config_(config), rng_(config.seed) {
  if (config.kind != DisturbanceKind::kRandom) return;
  // Butterworth low-pass w_c^2 / (s^2 + sqrt(2) w_c s + w_c^2), pre-warped Tustin.
  const double wc = 2.0 * jtf::kPi * config.bandwidth_Hz;
  const double c = wc / std::tan(wc * step_s / 2.0);
  const double norm = c * c + std::sqrt(2.0) * wc * c + wc * wc;
  b0_ = wc * wc / norm;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = (2.0 * wc * wc - 2.0 * c * c) / norm;
  a2_ = (c * c - std::sqrt(2.0) * wc * c + wc * wc) / norm;
  // Stationary output variance for unit white input: solve the discrete Lyapunov equation
  // P = F P F' + G G' of the filter's state-space form (y = b0 u + x1; F, G below).
  Eigen::Matrix2d F;
  F << -a1_, 1.0, -a2_, 0.0;
  Eigen::Vector2d G(b1_ - a1_ * b0_, b2_ - a2_ * b0_);
  Eigen::Matrix4d K = Eigen::Matrix4d::Identity() - Eigen::kroneckerProduct(F, F).eval();
  Eigen::Matrix2d GG = G * G.transpose();
  Eigen::Vector4d p = K.lu().solve(Eigen::Map<Eigen::Vector4d>(GG.data()));
  const double variance = p(0) + b0_ * b0_;  // y = x1 + b0 u, x1 uncorrelated with u
  noise_scale_ = config.rms_Nm / std::sqrt(variance);
}

double Disturbance::next_active(double t_s) {
  if (t_s < config_.start_s) return 0.0;
  switch (config_.kind) {
    case DisturbanceKind::kNone: return 0.0;
    case DisturbanceKind::kSine:
      return config_.amplitude_Nm * std::sin(config_.frequency_rad_s * (t_s - config_.start_s));
    case DisturbanceKind::kRandom: {
      const double x = noise_scale_ * rng_.gaussian();
      const double y = b0_ * x + s1_;
      s1_ = b1_ * x - a1_ * y + s2_;
      s2_ = b2_ * x - a2_ * y;
      return y;
    }
  }
  return 0.0;
}

}  // namespace jtf::sim
