#include "arm_control/adaptive_jtf.hpp"

#include <algorithm>

namespace jtf::arm_control {

const char* param_name(Param p) {
  switch (p) {
    case Param::kInertia: return "inertia_kgm2";
    case Param::kViscous: return "viscous_Nms_per_rad";
    case Param::kCoulomb: return "coulomb_Nm";
    case Param::kAlpha: return "alpha";
    case Param::kBeta: return "beta_Nm";
  }
  return "?";
}

Params rotor_parameters(const RotorModel& m, const Vec& alpha, const Vec& beta) {
  const int n = m.joints();
  Params rho(kParamsPerJoint * n);
  for (int i = 0; i < n; ++i) {
    rho(param_index(i, Param::kInertia)) =
        m.gear_ratio(i) * m.gear_ratio(i) * m.rotor_inertia_kgm2(i);
    rho(param_index(i, Param::kViscous)) = m.viscous_Nms_per_rad(i);
    rho(param_index(i, Param::kCoulomb)) = m.coulomb_Nm(i);
    rho(param_index(i, Param::kAlpha)) = alpha(i);
    rho(param_index(i, Param::kBeta)) = beta(i);
  }
  return rho;
}

AdaptiveJtf::AdaptiveJtf(const RotorModel& model, const AdaptiveGains& gains,
                         const Params& rho_hat0)
    : model_(model), gains_(gains), rho_hat_(rho_hat0), s_(Vec::Zero(model.joints())) {}

Params AdaptiveJtf::gamma() const {
  Params g(rho_hat_.size());
  for (int i = 0; i < model_.joints(); ++i) {
    g(param_index(i, Param::kInertia)) = gains_.gamma_inertia;
    g(param_index(i, Param::kViscous)) = gains_.gamma_viscous;
    g(param_index(i, Param::kCoulomb)) = gains_.gamma_coulomb;
    g(param_index(i, Param::kAlpha)) = gains_.gamma_alpha;
    g(param_index(i, Param::kBeta)) = gains_.gamma_beta;
  }
  return g;
}

Vec AdaptiveJtf::step(const ArmMeasurement& y, const ArmReference& r, double dt_s) {
  const int n = model_.joints();
  const RotorTerms t = rotor_terms(model_, y.theta_rad, y.theta_dot_rad_s);
  // eq. 16
  const Vec e = y.theta_rad - r.theta_rad;
  const Vec v = r.theta_dot_rad_s - gains_.Lambda_per_s * e;
  const Vec v_dot =
      r.theta_ddot_rad_s2 - gains_.Lambda_per_s * (y.theta_dot_rad_s - r.theta_dot_rad_s);
  s_ = y.theta_dot_rad_s - v;
  // The regressor Phi, row i at columns 5i..5i+4.
  const Vec accel = t.T * v_dot + t.T_dot * v;
  const Vec sgn = coulomb_shape(y.theta_dot_rad_s, model_.coulomb_velocity_rad_s);
  Eigen::Matrix<double, Eigen::Dynamic, kParamsPerJoint, 0, kMaxJoints, kParamsPerJoint> phi(
      n, kParamsPerJoint);
  for (int i = 0; i < n; ++i)
    phi.row(i) << accel(i), y.theta_dot_rad_s(i), sgn(i), y.tau_S_Nm(i), 1.0;
  // eq. 15: tau_M = Phi rho_hat - T^-T L s (T^T is unit upper triangular)
  Vec tau_M(n);
  for (int i = 0; i < n; ++i)
    tau_M(i) = phi.row(i).dot(rho_hat_.segment<kParamsPerJoint>(kParamsPerJoint * i));
  const Vec Ls = gains_.L_Nms_per_rad * s_;
  tau_M -= t.T.transpose().triangularView<Eigen::UnitUpper>().solve(Ls);
  // eq. 17: rho_hat' = -Gamma Phi^T (T s), then eq. 25's projection of alpha_hat
  const Vec Ts = t.T * s_;
  const Params g = gamma();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < kParamsPerJoint; ++k) {
      const int p = kParamsPerJoint * i + k;
      rho_hat_(p) -= dt_s * g(p) * phi(i, k) * Ts(i);
    }
  if (gains_.projection)
    for (int i = 0; i < n; ++i) {
      double& alpha_hat = rho_hat_(param_index(i, Param::kAlpha));
      alpha_hat = std::clamp(alpha_hat, -gains_.alpha_bar, gains_.alpha_bar);
    }
  return tau_M;
}

}  // namespace jtf::arm_control
