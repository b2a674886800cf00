#include "arm_control/rotor_model.hpp"

#include <cmath>

namespace jtf::arm_control {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// One DH step's rotation Rz(theta) Rx(alpha).
Mat3 dh_rotation(double theta, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Mat3 r;
  r << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,   //
      0.0, sa, ca;
  return r;
}

}  // namespace

Vec coulomb_shape(const Vec& w, double v_s) {
  return w.cwiseQuotient((w.array().square() + v_s * v_s).sqrt().matrix());
}

void coupling_matrix(const Vec& twist, const Vec& theta, const Vec& theta_dot, Mat& D, Mat& D_dot) {
  const int n = static_cast<int>(twist.size());
  Eigen::Matrix<double, 3, kMaxJoints> e, e_dot;
  Mat3 R = Mat3::Identity();
  Vec3 omega = Vec3::Zero();  // omega_{i-1}: the angular velocity of the link carrying e_i
  for (int i = 0; i < n; ++i) {
    e.col(i) = R.col(2);
    e_dot.col(i) = omega.cross(e.col(i));
    omega += e.col(i) * theta_dot(i);
    R = R * dh_rotation(theta(i), twist(i));
  }
  D.setZero(n, n);
  D_dot.setZero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) {
      D(i, j) = e.col(i).dot(e.col(j));
      D_dot(i, j) = e_dot.col(i).dot(e.col(j)) + e.col(i).dot(e_dot.col(j));
    }
}

RotorTerms rotor_terms(const RotorModel& m, const Vec& theta, const Vec& theta_dot) {
  const int n = m.joints();
  RotorTerms t;
  Mat D, D_dot;
  coupling_matrix(m.twist_rad, theta, theta_dot, D, D_dot);
  const Vec n_inv = m.gear_ratio.cwiseInverse();
  t.T = Mat::Identity(n, n) + n_inv.asDiagonal() * D;
  t.T_dot = n_inv.asDiagonal() * D_dot;
  t.J = m.gear_ratio.cwiseProduct(m.gear_ratio).cwiseProduct(m.rotor_inertia_kgm2);
  return t;
}

Vec friction_Nm(const RotorModel& m, const Vec& theta_dot) {
  return m.viscous_Nms_per_rad.cwiseProduct(theta_dot) +
         m.coulomb_Nm.cwiseProduct(coulomb_shape(theta_dot, m.coulomb_velocity_rad_s));
}

}  // namespace jtf::arm_control
