// The servo tick, top to bottom in the order of the block diagram (Fig. 8 of the chapter):
//   bridge ADC -> offset/gain correction -> tau_J (eq. 12) -> Q(s) tau_J -> PID on position
//   -> tau_Md = Q(s) tau_J + u (eq. 26, eq. 10) -> torque and slew limits -> motor command.
// The supervisor's latch sits between the measurements and the command, so a fault detected
// in this tick already commands the safe reaction in this tick.
#include <algorithm>
#include <bit>

#include "common/constants.hpp"
#include "firmware/faults.hpp"
#include "firmware/servo.hpp"

namespace jtf {
namespace {

// counts / cpr (truncated toward zero, as the / operator). A power-of-two cpr (the usual
// encoder) takes the shift a compiler emits for a constant power-of-two divisor: the same
// quotient without a 64-bit division in the tick (tens of cycles on the host, a library call
// on the Cortex-M4).
std::int64_t whole_turns(std::int64_t counts, std::int64_t cpr) {
  if ((cpr & (cpr - 1)) != 0) return counts / cpr;
  const int shift = std::countr_zero(static_cast<std::uint64_t>(cpr));
  const std::int64_t round_up = (counts >> 63) & (cpr - 1);  // cpr - 1 when counts < 0
  return (counts + round_up) >> shift;
}

// Position from the encoder, velocity by differencing the integer counts and a first-order
// low-pass (the derivative-on-measurement filter of the PID).
void update_encoder(Servo& s, std::int64_t counts) {
  const std::int64_t cpr = s.config.encoder.counts_per_rev;
  const float rad_per_count = s.constants.rad_per_count;
  const std::int64_t turns = whole_turns(counts, cpr);
  s.theta_rad = static_cast<float>(turns) * kTwoPiF +
                static_cast<float>(counts - turns * cpr) * rad_per_count;
  if (s.have_encoder) {
    const float raw_rad_s =
        static_cast<float>(counts - s.encoder_counts) * rad_per_count * s.config.rate_Hz;
    s.omega_rad_s += s.constants.velocity_blend * (raw_rad_s - s.omega_rad_s);
  }
  s.encoder_counts = counts;
  s.have_encoder = true;
}

}  // namespace

TickConstants tick_constants(const ServoConfig& config) {
  const float dt_s = 1.0f / config.rate_Hz;  // Servo::dt_s
  TickConstants k;
  k.rad_per_count = kTwoPiF / static_cast<float>(config.encoder.counts_per_rev);
  k.velocity_blend = dt_s / (config.encoder.velocity_filter_s + dt_s);
  k.slew_step_Nm = config.limits.slew_limit_Nm_per_s * dt_s;
  k.sensor_scale = torque_sensor_scale(config.sensor);
  return k;
}

float servo_tick_on(Servo& s, std::int32_t adc_counts, std::int64_t encoder_counts) {
  const ServoConfig& c = s.config;
  ++s.ticks;

  // 1-3. Bridge ADC -> tau_S -> tau_J = alpha tau_S + beta (eq. 12), with the sensor faults.
  FaultBits new_faults =
      torque_sensor_update(c.sensor, s.constants.sensor_scale, c.rate_Hz, s.sensor, adc_counts);
  const float tau_joint_Nm = s.sensor.tau_joint_Nm;

  // Rotor position and velocity. (The tick reads its measurements into locals: the stores to
  // the servo's fields below would otherwise make the compiler read them back from memory.)
  update_encoder(s, encoder_counts);
  const float theta_rad = s.theta_rad, omega_rad_s = s.omega_rad_s;

  // Setpoint watchdog.
  if (s.mode != Mode::kDisabled) {
    ++s.ticks_since_setpoint;
    const float silent_s = static_cast<float>(s.ticks_since_setpoint) * s.dt_s;
    if (c.supervisor.watchdog_timeout_s > 0.0f && silent_s > c.supervisor.watchdog_timeout_s)
      new_faults |= bit(Fault::kWatchdog);
  }

  // Supervisor: any fault latches and disables the servo until cleared.
  if (new_faults != 0) {
    s.faults |= new_faults;
    s.mode = Mode::kDisabled;
  }
  const bool ready = torque_sensor_zeroed(s.sensor);

  // 4. Q(s) tau_J: the torque feedforward of eq. 26. The filter runs every tick once the
  //    sensor is zeroed so that its state is always current.
  if (ready) s.q_feedforward_Nm = biquad_cascade_step(s.q_filter, s.q_state, tau_joint_Nm);
  const float q_term_Nm = s.jtf_enabled ? s.q_feedforward_Nm : 0.0f;

  // 5. u: the PID position loop, or the torque setpoint.
  switch (s.mode) {
    case Mode::kDisabled: s.u_Nm = 0.0f; break;
    case Mode::kTorque: s.u_Nm = s.torque_setpoint_Nm; break;
    case Mode::kPosition: {
      const PidInput in{s.position_setpoint.theta_rad, s.position_setpoint.omega_rad_s,
                        s.position_setpoint.tau_ff_Nm, theta_rad, omega_rad_s};
      s.u_Nm = pid_step(c.pid, s.dt_s, s.pid, in);
      break;
    }
  }

  // 6. tau_Md = Q(s) tau_J + u (eq. 26; eq. 10 with Q = 1). Disabled or faulted: the safe
  //    reaction instead.
  float tau_Md = 0.0f;
  bool bypass_slew = false;
  if (s.faults != 0) {
    if (c.supervisor.safe_reaction == SafeReaction::kDampedHold)
      tau_Md = -c.supervisor.damped_hold_kd * omega_rad_s;
    else
      bypass_slew = true;  // torque off now, not at the slew rate
  } else if (s.mode == Mode::kDisabled) {
    bypass_slew = true;
  } else {
    tau_Md = q_term_Nm + s.u_Nm;
  }

  // 7. Torque and slew limits: clamp(clamp(tau_Md, -limit, limit), previous - step,
  //    previous + step) as one clamp to [lo, hi], the torque limits clamped to the slew
  //    window: the same value for every tau_Md (clamp is monotone), with one clamp after the
  //    sum instead of two.
  const float limit = c.limits.torque_limit_Nm;
  float lo = -limit, hi = limit;
  if (!bypass_slew) {
    const float step = s.constants.slew_step_Nm;
    const float previous = s.tau_motor_cmd_Nm;
    lo = std::clamp(lo, previous - step, previous + step);
    hi = std::clamp(hi, previous - step, previous + step);
  }
  tau_Md = std::clamp(tau_Md, lo, hi);
  s.tau_motor_cmd_Nm = tau_Md;

  // 8. The motor command (servo_tick() sends it).
  return tau_Md;
}

}  // namespace jtf
