// PID position loop: u = kp e + I + kd (omega_d - omega) + tau_ff, e = theta_d - theta.
// The derivative acts on the measured velocity (filtered in the encoder stage), never on the
// setpoint; omega_d is the velocity feedforward and tau_ff the torque feedforward. This is the
// u of eq. 26 (in eq. 10 the position/velocity gains G_P, G_D play the same role).
#pragma once
#include "firmware/config.hpp"

namespace jtf {

struct PidState {
  float integral_Nm = 0.0f;  // I: the integral term, already multiplied by ki
};

struct PidInput {
  float theta_ref_rad;
  float omega_ref_rad_s;
  float tau_ff_Nm;
  float theta_rad;
  float omega_rad_s;
};

// One step at period dt_s; returns the limited output u.
float pid_step(const PidConfig& config, float dt_s, PidState& state, const PidInput& in);

// Bumpless transfer: sets the integral so that pid_step() with `in` returns u_previous
// (within the integrator limit).
void pid_initialise(const PidConfig& config, PidState& state, const PidInput& in,
                    float u_previous_Nm);

}  // namespace jtf
