// A joint PD controller for comparison: tau_M = K_P (theta_d - theta) + K_D (theta_d' - theta'),
// no model and no torque feedback.
#pragma once
#include "arm_control/arm_signals.hpp"

namespace jtf::arm_control {

struct PdGains {
  double kp_Nm_per_rad = 2000.0;
  // damping ratio 0.8 on the last joint (rotor + link 1.6 kg m^2), 0.26 on the base (15 kg m^2)
  double kd_Nms_per_rad = 90.0;
};

inline Vec pd_control(const PdGains& g, const ArmMeasurement& y, const ArmReference& r) {
  return g.kp_Nm_per_rad * (r.theta_rad - y.theta_rad) +
         g.kd_Nms_per_rad * (r.theta_dot_rad_s - y.theta_dot_rad_s);
}

}  // namespace jtf::arm_control
