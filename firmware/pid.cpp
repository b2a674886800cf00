#include "firmware/pid.hpp"

#include <algorithm>

namespace jtf {
namespace {

float proportional_derivative(const PidConfig& c, const PidInput& in) {
  return c.kp * (in.theta_ref_rad - in.theta_rad) + c.kd * (in.omega_ref_rad_s - in.omega_rad_s) +
         in.tau_ff_Nm;
}

}  // namespace

float pid_step(const PidConfig& c, float dt_s, PidState& state, const PidInput& in) {
  const float error_rad = in.theta_ref_rad - in.theta_rad;
  const float unlimited = proportional_derivative(c, in) + state.integral_Nm;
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
  state.integral_Nm = std::clamp(state.integral_Nm + integral_rate * dt_s, -c.integrator_limit_Nm,
                                 c.integrator_limit_Nm);
  return u;
}

void pid_initialise(const PidConfig& c, PidState& state, const PidInput& in, float u_previous_Nm) {
  state.integral_Nm = std::clamp(u_previous_Nm - proportional_derivative(c, in),
                                 -c.integrator_limit_Nm, c.integrator_limit_Nm);
}

}  // namespace jtf
