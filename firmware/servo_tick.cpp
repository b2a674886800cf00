// The servo tick, top to bottom in the order of the block diagram (Fig. 8 of the chapter):
//   bridge ADC -> offset/gain correction -> tau_J (eq. 12) -> Q(s) tau_J -> PID on position
//   -> tau_Md = Q(s) tau_J + u (eq. 26, eq. 10) -> torque and slew limits -> motor command.
// The supervisor's latch sits between the measurements and the command, so a fault detected
// in this tick already commands the safe reaction in this tick. The measurements are checked
// against the joint's limits (position, velocity, the encoder's plausibility) and the drive's
// report; a non-finite value anywhere latches kNotFinite and never reaches the motor.
#include <algorithm>
#include <bit>
#include <cmath>

#include "common/constants.hpp"
#include "firmware/faults.hpp"
#include "firmware/servo.hpp"
#include "firmware/supervisor.hpp"

namespace jtf {
namespace {

// counts / cpr (truncated toward zero, as the / operator). A power-of-two cpr (the usual
// encoder; cpr_shift = log2 cpr, precomputed) takes the shift a compiler emits for a constant
// power-of-two divisor: the same quotient without a 64-bit division in the tick (tens of
// cycles on the host, a library call on the Cortex-M4).
std::int64_t whole_turns(std::int64_t counts, std::int64_t cpr, int cpr_shift) {
  if (cpr_shift < 0) return counts / cpr;
  const std::int64_t round_up = (counts >> 63) & (cpr - 1);  // cpr - 1 when counts < 0
  return (counts + round_up) >> cpr_shift;
}

// float(v) for an int64. On 32-bit ARM the 64-bit conversion is a library call: through int32
// when v fits (one instruction); the same value, so the same rounding as the plain conversion the
// host does in one instruction.
float to_float(std::int64_t v) {
#if defined(__arm__)
  const auto narrow = static_cast<std::int32_t>(v);
  return narrow == v ? static_cast<float>(narrow) : static_cast<float>(v);
#else
  return static_cast<float>(v);
#endif
}

// Position from the encoder, velocity by differencing the integer counts and a first-order
// low-pass (the derivative-on-measurement filter of the PID). Returns the position step since
// the previous tick (0 on the first), for the plausibility check.
float update_encoder(Servo& s, std::int64_t counts) {
  const std::int64_t cpr = s.config.encoder.counts_per_rev;
  const float rad_per_count = s.constants.rad_per_count;
  const std::int64_t turns = whole_turns(counts, cpr, s.constants.cpr_shift);
  s.theta_rad = to_float(turns) * kTwoPiF + to_float(counts - turns * cpr) * rad_per_count;
  float step_rad = 0.0f;
  if (s.have_encoder) {
    step_rad = to_float(counts - s.encoder_counts) * rad_per_count;
    const float raw_rad_s = step_rad * s.config.rate_Hz;
    s.omega_rad_s =
        zero_if_decayed(s.omega_rad_s + s.constants.velocity_blend * (raw_rad_s - s.omega_rad_s));
  }
  s.encoder_counts = counts;
  s.have_encoder = true;
  return step_rad;
}

// All finite: x * 0 is 0 for a finite x and NaN for a NaN or an infinity, so the sum of the
// products is exactly 0 only when every value is finite (one comparison instead of one per value).
template <class... T>
bool all_finite(T... x) {
  return ((x * 0.0f) + ...) == 0.0f;
}

// Up by one while `condition` holds, down by one (to 0) while it does not: it reaches n after n
// ticks in a row, or after n / (2 d - 1) ticks of a condition holding a fraction d > 1/2 of the
// time.
std::uint32_t leaky_count(std::uint32_t count, bool condition) {
  return condition ? count + 1 : (count > 0 ? count - 1 : 0);
}

// The measurement faults of the limits (config.hpp LimitsConfig) and of the drive's report.
FaultBits limit_faults(const LimitsConfig& l, const TickConstants& k, float theta_rad,
                       float omega_rad_s, float step_rad, const hal::MotorStatus& motor) {
  FaultBits f = 0;
  if (std::fabs(step_rad) > l.max_encoder_step_rad) f |= bit(Fault::kEncoderError);
  if (std::fabs(omega_rad_s) > l.max_velocity_rad_s) f |= bit(Fault::kOverspeed);
  if (theta_rad < k.theta_fault_min_rad || theta_rad > k.theta_fault_max_rad)
    f |= bit(Fault::kPositionLimit);
  if (motor.fault) f |= bit(Fault::kDriveFault);
  if (motor.lost) f |= bit(Fault::kDriveLost);
  return f;
}

}  // namespace

TickConstants tick_constants(const ServoConfig& config) {
  const float dt_s = 1.0f / config.rate_Hz;  // Servo::dt_s
  TickConstants k;
  const std::int64_t cpr = config.encoder.counts_per_rev;
  k.rad_per_count = kTwoPiF / static_cast<float>(cpr);
  k.cpr_shift = (cpr & (cpr - 1)) == 0 ? std::countr_zero(static_cast<std::uint64_t>(cpr)) : -1;
  k.velocity_blend = dt_s / (config.encoder.velocity_filter_s + dt_s);
  k.slew_step_Nm = config.limits.slew_limit_Nm_per_s * dt_s;
  k.theta_fault_min_rad = config.limits.position_min_rad - config.limits.position_margin_rad;
  k.theta_fault_max_rad = config.limits.position_max_rad + config.limits.position_margin_rad;
  k.following_error_ticks =
      static_cast<std::uint32_t>(std::ceil(config.limits.following_error_s * config.rate_Hz));
  k.saturation_ticks =
      static_cast<std::uint32_t>(std::ceil(config.limits.saturation_s * config.rate_Hz));
  k.sensor_scale = torque_sensor_scale(config.sensor);
  return k;
}

float servo_tick_on(Servo& s, const TickInputs& in) {
  const ServoConfig& c = s.config;
  ++s.ticks;

  // 1-3. Bridge ADC -> tau_S -> tau_J = alpha tau_S + beta (eq. 12), with the sensor faults.
  FaultBits new_faults =
      torque_sensor_update(c.sensor, s.constants.sensor_scale, c.rate_Hz, s.sensor, in.adc_counts);
  // The same conversion served for max_stale_ticks ticks: the ADC stopped converting.
  if (in.adc_sequence != 0) {
    s.adc_stale_ticks = in.adc_sequence == s.adc_sequence ? s.adc_stale_ticks + 1 : 0;
    s.adc_sequence = in.adc_sequence;
    if (s.adc_stale_ticks >= static_cast<std::uint32_t>(c.sensor.max_stale_ticks))
      new_faults |= bit(Fault::kAdcStale);
  }
  const float tau_joint_Nm = s.sensor.tau_joint_Nm;

  // Rotor position and velocity. (The tick reads its measurements into locals: the stores to
  // the servo's fields below would otherwise make the compiler read them back from memory.)
  const float step_rad = update_encoder(s, in.encoder_counts);
  const float theta_rad = s.theta_rad, omega_rad_s = s.omega_rad_s;

  // The auto-zero averages a joint at rest only: while the rotor moves it starts over.
  if (!torque_sensor_zeroed(s.sensor) &&
      std::fabs(omega_rad_s) > c.sensor.autozero_max_velocity_rad_s) [[unlikely]]
    torque_sensor_start(c.sensor, s.sensor);

  // The joint's limits, the encoder's plausibility, the drive's report. (The measurements are
  // finite by construction: integers times finite, validated constants, and a stable filter.)
  new_faults |= limit_faults(c.limits, s.constants, theta_rad, omega_rad_s, step_rad, in.motor);
  if (in.encoder_failed) new_faults |= bit(Fault::kEncoderError);

  // Setpoint watchdog.
  if (s.mode != Mode::kDisabled) {
    ++s.ticks_since_setpoint;
    const float silent_s = static_cast<float>(s.ticks_since_setpoint) * s.dt_s;
    if (c.supervisor.watchdog_timeout_s > 0.0f && silent_s > c.supervisor.watchdog_timeout_s)
      new_faults |= bit(Fault::kWatchdog);
  }

  // Too long far from the setpoint, or at the torque limit (counted by the previous ticks).
  if (s.following_error_ticks >= s.constants.following_error_ticks)
    new_faults |= bit(Fault::kFollowingError);
  if (s.saturated_ticks >= s.constants.saturation_ticks) new_faults |= bit(Fault::kSaturation);

  // Supervisor: any fault latches and disables the servo until cleared (the one latch).
  servo_report_faults(s, new_faults);
  const bool ready = torque_sensor_zeroed(s.sensor);

  // 4. Q(s) tau_J: the torque feedforward of eq. 26. The filter runs every tick once the
  //    sensor is zeroed so that its state is always current.
  if (ready) s.q_feedforward_Nm = biquad_cascade_step(s.q_filter, s.q_state, tau_joint_Nm);
  const float q_term_Nm = s.jtf_enabled ? s.q_feedforward_Nm : 0.0f;

  // 5. u: the PID position loop, or the torque setpoint.
  switch (s.mode) {
    case Mode::kDisabled:
      s.u_Nm = 0.0f;
      s.following_error_ticks = 0;
      break;
    case Mode::kTorque: {
      // Held back at a limit: no torque that pushes the joint further beyond it.
      const float u = s.torque_setpoint_Nm;
      const bool outward = (theta_rad <= c.limits.position_min_rad && u < 0.0f) ||
                           (theta_rad >= c.limits.position_max_rad && u > 0.0f);
      s.u_Nm = outward ? 0.0f : u;
      s.following_error_ticks = 0;
      break;
    }
    case Mode::kPosition: {
      // The setpoint clamped into the joint's range.
      const float theta_ref = std::clamp(s.position_setpoint.theta_rad, c.limits.position_min_rad,
                                         c.limits.position_max_rad);
      const PidInput pid_in{theta_ref, s.position_setpoint.omega_rad_s,
                            s.position_setpoint.tau_ff_Nm, theta_rad, omega_rad_s};
      s.u_Nm = pid_step(c.pid, s.dt_s, s.pid, pid_in);
      // Following error: far from the setpoint for too long (the fault latches next tick). A
      // leaky count (up when far, down when not) so that a joint swinging far from its setpoint
      // most of the time faults too.
      const bool far = std::fabs(theta_ref - theta_rad) > c.limits.max_following_error_rad;
      s.following_error_ticks = leaky_count(s.following_error_ticks, far);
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
  // Sustained saturation: at the torque limit for too long (the fault latches next tick).
  s.saturated_ticks = leaky_count(s.saturated_ticks, std::fabs(tau_Md) >= limit);

  // Nothing non-finite reaches the motor: a filter or loop that blew up latches kNotFinite and
  // commands zero torque. A NaN anywhere upstream reaches tau_Md (the clamps pass it on); an
  // infinite Q(s) tau_J would be clamped to the limit, so it is checked itself (u is finite: a
  // clamped PID of finite inputs, or a validated setpoint).
  if (!all_finite(tau_Md, s.q_feedforward_Nm)) {
    servo_report_faults(s, bit(Fault::kNotFinite));
    tau_Md = 0.0f;
  }
  s.tau_motor_cmd_Nm = tau_Md;

  // 8. The motor command (servo_tick() sends it).
  return tau_Md;
}

}  // namespace jtf
