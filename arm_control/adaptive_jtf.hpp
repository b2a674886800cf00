// Adaptive JTF with uncalibrated torque sensors (section 6.1, eqs. 13-17, the projection of
// eq. 25). In the rotor coordinates of eq. 9 with tau_J = alpha tau_S + beta (eq. 12):
//   J (T theta'' + T' theta') + b(theta') + alpha tau_S + beta = tau_M,
// and with v = theta_d' - Lambda (theta - theta_d), s = theta' - v (eq. 16) the left side at
// (v', v) is Phi rho, linear in rho = [J_i, b_v,i, F_c,i, alpha_i, beta_i] per joint:
//   Phi_i = [(T v' + T' v)_i, theta'_i, sgn_s(theta'_i), tau_S,i, 1].
// Pre-multiplied by T^T (eq. 13) it is the chapter's Y_s rho_s = M_R v' + C_R v + T^T(...),
// Y = T^T Phi, so eq. 15 is tau_M = T^-T (Y rho_hat - L s) = Phi rho_hat - T^-T L s and eq. 17
// rho_hat' = -Gamma Y^T s = -Gamma Phi^T (T s). Then M_R s' + C_R s + L s = Y rho~ (eq. 18) and
// V = 1/2 s^T M_R s + 1/2 rho~^T Gamma^-1 rho~ has V' = -s^T L s (eq. 19).
// The kinematic parameters rho_t (the twists in T) are taken as known, as section 6.2 does:
// the controller's T is built from the model's twists.
// Projection (eq. 25, Remark 2): alpha_hat_i is kept within [-alpha_bar, alpha_bar]; each step
// integrates eq. 17 over dt and clips alpha_hat_i there, which is eq. 25's law in the limit.
#pragma once
#include "arm_control/arm_signals.hpp"

namespace jtf::arm_control {

inline constexpr int kParamsPerJoint = 5;
enum class Param : int { kInertia = 0, kViscous = 1, kCoulomb = 2, kAlpha = 3, kBeta = 4 };
using Params = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kParamsPerJoint * kMaxJoints, 1>;
inline int param_index(int joint, Param p) { return kParamsPerJoint * joint + static_cast<int>(p); }
const char* param_name(Param p);  // "inertia_kgm2", "viscous_Nms_per_rad", ...

struct AdaptiveGains {
  double Lambda_per_s = 20.0;   // eq. 16
  double L_Nms_per_rad = 40.0;  // eq. 15
  // Gamma (eq. 17), diagonal, one gain per kind of parameter (units: the parameter's squared
  // per N·m·s), chosen by hand on the default arm: the adaptive error falls to a tenth of
  // plain JTF's within a 30 s run with 30 % gain errors (test_arm_run) without exciting the
  // sensor modes.
  double gamma_inertia = 0.05;
  double gamma_viscous = 5.0;
  double gamma_coulomb = 0.2;
  double gamma_alpha = 1.0e-2;
  double gamma_beta = 10.0;
  // Eq. 25's bound on |alpha_hat_i|. Remark 2 asks alpha_bar <= alpha_i / sigma(R); on the
  // default arm sigma(R) reaches 0.945 (the base joint's 14 kg m^2 of links on 1 kg m^2 of
  // rotor), so 2 holds only alpha_hat away from gross errors: test_arm_run uses 1.03.
  double alpha_bar = 2.0;
  bool projection = true;
  // The twist angles learnt too (rho_t unknown: arm_control/adaptive_twists.hpp, n <= 3), with
  // this Gamma for each kinematic coefficient p_l (a product of cosines and sines of the twists).
  bool adapt_twists = false;
  double gamma_twist = 1.0e-4;
};

// rho for a model and a sensor calibration (alpha, beta): the true parameters of an arm, or
// the nominal ones the adaptation starts from.
Params rotor_parameters(const RotorModel& m, const Vec& alpha, const Vec& beta_Nm);

class AdaptiveJtf {
 public:
  AdaptiveJtf(const RotorModel& model, const AdaptiveGains& gains, const Params& rho_hat0);

  // tau_M of eq. 15 from the current estimates, then rho_hat advanced by dt along eq. 17.
  Vec step(const ArmMeasurement& y, const ArmReference& r, double dt_s);

  const Params& rho_hat() const { return rho_hat_; }
  const Vec& s() const { return s_; }  // eq. 16 at the last step
  Params gamma() const;                // the diagonal of Gamma
  const AdaptiveGains& gains() const { return gains_; }

 private:
  RotorModel model_;
  AdaptiveGains gains_;
  Params rho_hat_;
  Vec s_;
};

}  // namespace jtf::arm_control
