// JTF inverse dynamics (eq. 10): the measured joint torque plus the rotor model only,
//   tau_Md = tau_J + u,  u = J T (theta_d'' + G_D e' + G_P e) + J T' theta' + b(theta'),
// e = theta_d - theta. tau_J is read from the sensors through the nominal calibration
// tau_J = alpha tau_S + beta (eq. 12 with the controller's alpha, beta). With exact parameters
// the closed loop is e'' + G_D e' + G_P e = 0 in every joint.
#pragma once
#include "arm_control/arm_signals.hpp"

namespace jtf::arm_control {

struct JtfGains {
  double G_P_per_s2 = 400.0;  // w_n = 20 rad/s
  double G_D_per_s = 40.0;    // critical damping
};

struct SensorCalibration {
  Vec alpha;    // the gains the controller assumes (1: the nominal calibration)
  Vec beta_Nm;  // and the offsets (0)
};

Vec jtf_inverse_dynamics(const RotorModel& m, const SensorCalibration& cal, const JtfGains& g,
                         const ArmMeasurement& y, const ArmReference& r);

}  // namespace jtf::arm_control
