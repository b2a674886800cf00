// Adaptive JTF that also learns the twist angles (section 6.1 with rho_t unknown: eqs. 14-18 as
// printed, T = T(theta, rho_t)). For n <= 3 joints.
//
// The coupling (eq. 8): d_ij = e_i^T e_j = z^T Rx(a_j) Rz(theta_j+1) Rx(a_j+1) ... Rx(a_i-1) z
// (0-based, i > j). Each Rx(a) = A_one + cos a A_cos + sin a A_sin, so d_ij is a sum of terms
// p_l f_l(theta): p_l a product over the twists a_j..a_i-1 of 1, cos a_k or sin a_k (rho_t, the
// kinematic parameters: c1, c2, c1 c2 and s1 s2 for three joints, as in Example 1), f_l a known
// function of the angles. So D = sum_l p_l E_l(theta), T = I + N^-1 D (the gear ratios known).
//
// Eq. 14's regressor with T unknown: Y_s rho_s = T^T w, w = J (T v' + T' v) + b + alpha tau_S +
// beta. Row i of w is linear in its first-level parameters theta1_i = [J_i, b_v,i, F_c,i,
// alpha_i, beta_i, J_i p_l / n_i for the terms l of row i]; T^T w = w + D^T N^-1 w adds, for
// each term l (row i_l, column j_l), p_l f_l / n_i_l times row i_l of w to row j_l: linear in
// the products pi_l = p_l theta1_i_l. So rho_s = [theta1, pi] (the kinematic parameters appear
// in it again, combined with the others, as the chapter says) and rho_t = p.
//
// Control (eq. 15): tau_M = T_hat^-T (Y_s rho_hat_s - L s), T_hat = I + N^-1 D(p_hat) (unit lower
// triangular: det 1 whatever p_hat). Then (eq. 18) M_R s' + C_R s + L s = Y_s rho~_s - Y_t p~
// with rho~ = rho_hat - rho and T~^T tau_M = Y_t p~, Y_t's column l = e_j_l f_l tau_M,i_l / n_i_l,
// so the update of eq. 17 with Y = [Y_s, -Y_t], rho_hat' = -Gamma Y^T s, gives V' = -s^T L s for
// V = 1/2 s^T M_R s + 1/2 rho~^T Gamma^-1 rho~ (eq. 19). Projections (each one clips a
// parameter to an interval holding its true value, the Gamma-weighted projection for a diagonal
// Gamma, so V' <= -s^T L s still): eq. 25's |alpha_hat_i| <= alpha_bar on the first-level
// alpha_i, and |p_hat_l| <= 1 (products of cosines and sines).
// Host library, Eigen with fixed maximum sizes: the step allocates nothing.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "arm_control/adaptive_jtf.hpp"

namespace jtf::arm_control {

inline constexpr int kMaxTwistJoints = 3;
inline constexpr int kMaxCouplingTerms = 4;  // c1, c2, c1 c2, s1 s2 for three joints
inline constexpr int kMaxTwistParams = 64;   // theta1 (19) + pi (30) + p (4) for three joints
using TwistParams = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTwistParams, 1>;

// One term p_l f_l(theta) of d_row,col.
struct CouplingTerm {
  int row = 0, col = 0;  // 0-based, row > col
  // For each twist k in [col, row - 1]: kOne, kCos or kSin.
  enum class Factor : std::uint8_t { kOne, kCos, kSin };
  std::array<Factor, kMaxTwistJoints> factor{};
  std::string name() const;  // "c1", "c1 c2", "s1 s2" (1-based twist numbers)
};

// The terms of D for n joints (n <= kMaxTwistJoints): those whose f_l is not identically zero.
int coupling_terms(int n, std::array<CouplingTerm, kMaxCouplingTerms>& terms);
// p_l at the twists a.
double coupling_coefficient(const CouplingTerm& t, const Vec& twist_rad);
// f_l(theta) and its rate along theta'.
void coupling_function(const CouplingTerm& t, const Vec& theta_rad, const Vec& theta_dot_rad_s,
                       double& f, double& f_dot);

// The layout of rho = [theta1 by rows, pi by terms, p].
struct TwistLayout {
  int joints = 0, terms = 0;
  std::array<CouplingTerm, kMaxCouplingTerms> term{};
  std::array<int, kMaxTwistJoints> row_start{}, row_size{};  // theta1 of each row
  std::array<int, kMaxCouplingTerms> term_in_row{};          // its entry within theta1 of its row
  std::array<int, kMaxCouplingTerms> pi_start{};             // pi_l: row_size[row] entries
  int p_start = 0, size = 0;
};
TwistLayout twist_layout(int joints);

// rho for a model (its twists, gear ratios, rotor, friction) and a sensor calibration: the true
// parameters of an arm, or the nominal ones the adaptation starts from.
TwistParams twist_parameters(const TwistLayout& layout, const RotorModel& m, const Vec& alpha,
                             const Vec& beta_Nm);

class AdaptiveJtfTwists {
 public:
  // `model`: what the controller is told (its twists only the start of rho_t's estimate).
  // rho_hat0 from twist_parameters(). n <= kMaxTwistJoints (else std::invalid_argument).
  AdaptiveJtfTwists(const RotorModel& model, const AdaptiveGains& gains,
                    const TwistParams& rho_hat0);

  // tau_M of eq. 15, then rho_hat advanced by dt along eq. 17 and the projections.
  Vec step(const ArmMeasurement& y, const ArmReference& r, double dt_s);

  // Y_s rho (eq. 14) at (v', v) for any rho of the layout; with the true rho it is
  // T^T (J (T v' + T' v) + b + alpha tau_S + beta) of the true arm.
  Vec regressor_times(const TwistParams& rho, const ArmMeasurement& y, const Vec& v_dot,
                      const Vec& v) const;

  const TwistLayout& layout() const { return layout_; }
  const TwistParams& rho_hat() const { return rho_hat_; }
  TwistParams gamma() const;  // the diagonal of Gamma
  // The first-level estimates of joint i as AdaptiveJtf's five (Param).
  double estimate(int joint, Param p) const;

 private:
  struct Rows;  // the first-level regressor rows at one state
  Rows rows(const ArmMeasurement& y, const Vec& v_dot, const Vec& v) const;
  Vec regressor_times(const TwistParams& rho, const Rows& r) const;

  RotorModel model_;
  AdaptiveGains gains_;
  TwistLayout layout_;
  TwistParams rho_hat_;
};

}  // namespace jtf::arm_control
