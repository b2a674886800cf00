// PID position loop: u = kp e + I + kd (omega_d - omega) + tau_ff, e = theta_d - theta.
// The derivative acts on the measured velocity (filtered in the encoder stage), never on the
// setpoint; omega_d is the velocity feedforward and tau_ff the torque feedforward. This is the
// u of eq. 26 (in eq. 10 the position/velocity gains G_P, G_D play the same role).
#pragma once
#include <algorithm>
#include <cmath>

#include "firmware/config.hpp"

namespace jtf {

// A first-order decay toward zero (the velocity filter of a joint at rest, the integral's
// bleed with ki = 0) ends in the float's subnormal range (below 1.2e-38) and can stay there:
// once the decrement rounds to zero the value no longer moves. Every operation on it then takes
// a host CPU's slow path (the simulated joint at rest ran 1.6 times slower). Below
// kDecayedToZero the value is zero: over 25 orders of magnitude under anything the joint
// resolves (one encoder count per tick is above 1e-3 rad/s).
inline constexpr float kDecayedToZero = 1e-30f;
inline float zero_if_decayed(float x) { return std::fabs(x) < kDecayedToZero ? 0.0f : x; }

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

// Without an integrator (ki = 0) the integral term only holds the offset of a bumpless transfer:
// it then bleeds to zero with this time constant, so the loop ends as the configured PD.
inline constexpr float kTransferBleedS = 0.1f;

// kp e + kd (omega_d - omega) + tau_ff: the terms without the integral.
inline float pid_proportional_derivative(const PidConfig& c, const PidInput& in) {
  return c.kp * (in.theta_ref_rad - in.theta_rad) + c.kd * (in.omega_ref_rad_s - in.omega_rad_s) +
         in.tau_ff_Nm;
}

// One step at period dt_s; returns the limited output u. Inline: a step of the servo tick
// (servo_tick.cpp).
inline float pid_step(const PidConfig& c, float dt_s, PidState& state, const PidInput& in) {
  const float error_rad = in.theta_ref_rad - in.theta_rad;
  const float unlimited = pid_proportional_derivative(c, in) + state.integral_Nm;
  const float u = std::clamp(unlimited, -c.output_limit_Nm, c.output_limit_Nm);

  float integral_rate = c.ki * error_rad;  // N·m/s
  if (c.anti_windup == AntiWindup::kClamp) {
    // Conditional integration: stop integrating in the direction that deepens saturation.
    const bool pushing_up = unlimited > c.output_limit_Nm && integral_rate > 0.0f;
    const bool pushing_down = unlimited < -c.output_limit_Nm && integral_rate < 0.0f;
    if (pushing_up || pushing_down) integral_rate = 0.0f;
  } else {
    // Back-calculation: bleed the integral by the saturation excess.
    integral_rate += c.back_calculation_gain_per_s * (u - unlimited);
  }
  if (c.ki == 0.0f) integral_rate -= state.integral_Nm / kTransferBleedS;  // the offset bleeds
  state.integral_Nm = zero_if_decayed(std::clamp(state.integral_Nm + integral_rate * dt_s,
                                                 -c.integrator_limit_Nm, c.integrator_limit_Nm));
  return u;
}

// Bumpless transfer: sets the integral so that pid_step() with `in` returns u_previous
// (within the integrator limit).
void pid_initialise(const PidConfig& config, PidState& state, const PidInput& in,
                    float u_previous_Nm);

}  // namespace jtf
