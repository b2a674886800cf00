#include "arm_control/jtf_inverse_dynamics.hpp"

namespace jtf::arm_control {

Vec jtf_inverse_dynamics(const RotorModel& m, const SensorCalibration& cal, const JtfGains& g,
                         const ArmMeasurement& y, const ArmReference& r) {
  const RotorTerms t = rotor_terms(m, y.theta_rad, y.theta_dot_rad_s);
  const Vec e = r.theta_rad - y.theta_rad;
  const Vec e_dot = r.theta_dot_rad_s - y.theta_dot_rad_s;
  const Vec a = r.theta_ddot_rad_s2 + g.G_D_per_s * e_dot + g.G_P_per_s2 * e;
  // eq. 10
  const Vec u =
      t.J.cwiseProduct(t.T * a + t.T_dot * y.theta_dot_rad_s) + friction_Nm(m, y.theta_dot_rad_s);
  const Vec tau_J = cal.alpha.cwiseProduct(y.tau_S_Nm) + cal.beta_Nm;  // eq. 12
  return tau_J + u;
}

}  // namespace jtf::arm_control
