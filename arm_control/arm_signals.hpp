// What an arm controller reads and is asked to follow, per joint.
#pragma once
#include "arm_control/rotor_model.hpp"

namespace jtf::arm_control {

struct ArmMeasurement {
  Vec theta_rad;        // the rotor angles after the gearbox (encoders)
  Vec theta_dot_rad_s;  // their rates
  Vec tau_S_Nm;         // the torque sensors' outputs converted with the nominal calibration
};

struct ArmReference {
  Vec theta_rad, theta_dot_rad_s, theta_ddot_rad_s2;  // theta_d and its derivatives
};

}  // namespace jtf::arm_control
