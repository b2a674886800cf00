#include "firmware/pid.hpp"

#include <algorithm>

namespace jtf {

void pid_initialise(const PidConfig& c, PidState& state, const PidInput& in, float u_previous_Nm) {
  state.integral_Nm = std::clamp(u_previous_Nm - pid_proportional_derivative(c, in),
                                 -c.integrator_limit_Nm, c.integrator_limit_Nm);
}

}  // namespace jtf
