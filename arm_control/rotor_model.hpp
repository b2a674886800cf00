// The rotor half-model the arm controllers know (chapter section 5.2, eq. 9):
//   J T(theta) theta'' + J T'(theta, theta') theta' + b(theta') = tau_M - tau_J
// with J = diag(n_i^2 J_i), T = I + N^-1 D(theta), D lower triangular with d_ij = e_i^T e_j
// (eq. 8), the joint axes e_i = z_{i-1} from the Denavit-Hartenberg twists (only the rotations
// matter: d_ij depends on alpha_j..alpha_{i-1} and theta_{j+1}..theta_{i-1}).
// Host library, Eigen with a fixed maximum size (7 joints): nothing here allocates.
#pragma once
#include <Eigen/Dense>

namespace jtf::arm_control {

inline constexpr int kMaxJoints = 7;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;

struct RotorModel {
  Vec twist_rad;                         // alpha_i
  Vec gear_ratio;                        // n_i
  Vec rotor_inertia_kgm2;                // J_i about the rotor axis (before the gearbox)
  Vec viscous_Nms_per_rad;               // b_v,i (after the gearbox)
  Vec coulomb_Nm;                        // F_c,i
  double coulomb_velocity_rad_s = 0.01;  // v_s of b(w) = b_v w + F_c w / sqrt(w^2 + v_s^2)
  int joints() const { return static_cast<int>(twist_rad.size()); }
};

// The smooth sign w / sqrt(w^2 + v_s^2) of the Coulomb friction model.
Vec coulomb_shape(const Vec& theta_dot_rad_s, double v_s);

// D(theta) (eq. 8) and its rate D' along theta': e_i' = omega_{i-1} x e_i with
// omega_{i-1} = sum_{j<i} e_j theta'_j (eq. 6).
void coupling_matrix(const Vec& twist_rad, const Vec& theta_rad, const Vec& theta_dot_rad_s, Mat& D,
                     Mat& D_dot);

// The terms of eq. 9 at one state: T = I + N^-1 D, T' = N^-1 D', J = diag(n^2 J_rotor).
struct RotorTerms {
  Mat T, T_dot;
  Vec J;  // the diagonal of J
};
RotorTerms rotor_terms(const RotorModel& m, const Vec& theta_rad, const Vec& theta_dot_rad_s);

// The friction b(theta') of the model.
Vec friction_Nm(const RotorModel& m, const Vec& theta_dot_rad_s);

}  // namespace jtf::arm_control
