// Configuration and commands of the servo core. None of these run inside the tick; each either
// takes effect whole or, on a rejection, changes nothing.
#include <cmath>

#include "common/constants.hpp"
#include "firmware/faults.hpp"
#include "firmware/servo.hpp"

namespace jtf {
namespace {

bool finite(float x) { return std::isfinite(x); }

bool same_tf(const ContinuousTf& a, const ContinuousTf& b) {
  if (a.num_len != b.num_len || a.den_len != b.den_len) return false;
  for (int i = 0; i < a.num_len; ++i)
    if (a.num[i] != b.num[i]) return false;
  for (int i = 0; i < a.den_len; ++i)
    if (a.den[i] != b.den[i]) return false;
  return true;
}

// The u that keeps tau_Md continuous if the loop took over now (bumpless transfer).
float u_for_continuity(const Servo& s) {
  return s.tau_motor_cmd_Nm - (s.jtf_enabled ? s.q_feedforward_Nm : 0.0f);
}

}  // namespace

const char* to_string(CommandResult result) {
  switch (result) {
    case CommandResult::kOk: return "ok";
    case CommandResult::kNotFinite: return "rejected: NaN or Inf in the command";
    case CommandResult::kOutOfRange: return "rejected: value out of range";
    case CommandResult::kFaulted: return "rejected: a fault is latched, clear it first";
    case CommandResult::kNotReady: return "rejected: torque sensor auto-zero not finished";
  }
  return "unknown";
}

const char* to_string(Fault fault) {
  for (const FaultName& f : kFaultNames)
    if (f.fault == fault) return f.name;
  return "unknown";
}

ConfigStatus servo_init(Servo& s, const ServoConfig& config) {
  BiquadCascade q;
  const ConfigStatus status = check_servo_config(config, q);
  if (!status.ok) return status;
  s = Servo{};
  s.config = config;
  s.q_filter = q;
  s.dt_s = 1.0f / config.rate_Hz;
  s.constants = tick_constants(config);
  torque_sensor_start(config.sensor, s.sensor);
  return status;
}

ConfigStatus servo_configure(Servo& s, const ServoConfig& config) {
  BiquadCascade q;
  const ConfigStatus status = check_servo_config(config, q);
  if (!status.ok) return status;
  const bool needs_disabled = config.rate_Hz != s.config.rate_Hz ||
                              config.sensor.adc_bits != s.config.sensor.adc_bits ||
                              config.sensor.adc_full_scale_V != s.config.sensor.adc_full_scale_V ||
                              config.encoder.counts_per_rev != s.config.encoder.counts_per_rev;
  if (needs_disabled && s.mode != Mode::kDisabled)
    return {false, "servo", "rate, ADC or encoder settings change only while disabled"};
  // Q biquads set directly (servo_set_q_biquads) stay in force unless Q(s) itself changes.
  const bool q_changed = !same_tf(config.q_filter, s.config.q_filter) ||
                         config.q_prewarp_rad_s != s.config.q_prewarp_rad_s ||
                         config.rate_Hz != s.config.rate_Hz;
  s.config = config;
  s.dt_s = 1.0f / config.rate_Hz;
  s.constants = tick_constants(config);
  if (q_changed) {
    s.q_filter = q;
    s.q_state = BiquadState{};  // a new Q starts from rest
  }
  return status;
}

double q_peak_gain(const BiquadCascade& q, float rate_Hz) {
  // |Q(e^{jwT})| at DC and on a log grid from 1e-4 of Nyquist to Nyquist; NaN counts as Inf.
  const double rate = static_cast<double>(rate_Hz);
  const double nyquist_rad_s = kPi * rate;
  double peak = 0.0;
  for (int k = -1; k < kQGainGridPoints; ++k) {
    const double w =
        k < 0 ? 0.0 : nyquist_rad_s * std::pow(1.0e-4, 1.0 - k / (kQGainGridPoints - 1.0));
    const double gain = std::abs(biquad_cascade_response(q, w, rate));
    if (!(gain <= peak)) peak = std::isnan(gain) ? static_cast<double>(INFINITY) : gain;
  }
  return peak;
}

CommandResult servo_set_q_biquads(Servo& s, const BiquadCascade& q) {
  if (q.count < 0 || q.count > kMaxBiquads) return CommandResult::kOutOfRange;
  if (!finite(q.gain)) return CommandResult::kNotFinite;
  for (int i = 0; i < q.count; ++i) {
    const Biquad& b = q.section[i];
    for (float v : {b.b0, b.B1, b.B2, b.A1, b.A2})
      if (!finite(v)) return CommandResult::kNotFinite;
    // Poles strictly inside the unit circle, decided in delta form (biquad_is_stable).
    if (!biquad_is_stable(b)) return CommandResult::kOutOfRange;
  }
  // A bounded gain too: stable poles with huge coefficients drive the state to Inf within a few
  // ticks (config time: not the tick's work).
  if (!(q_peak_gain(q, s.config.rate_Hz) <= kMaxQPeakGain)) return CommandResult::kOutOfRange;
  s.q_filter = q;
  s.q_state = BiquadState{};
  return CommandResult::kOk;
}

CommandResult servo_set_mode(Servo& s, Mode mode) {
  if (mode == Mode::kDisabled) {
    s.mode = mode;
    return CommandResult::kOk;
  }
  if (mode != Mode::kTorque && mode != Mode::kPosition) return CommandResult::kOutOfRange;
  if (s.faults != 0) return CommandResult::kFaulted;
  if (!torque_sensor_zeroed(s.sensor)) return CommandResult::kNotReady;
  if (mode == s.mode) return CommandResult::kOk;

  // Bumpless transfer: the new mode starts from the torque being commanded now.
  if (mode == Mode::kTorque) {
    s.torque_setpoint_Nm = u_for_continuity(s);
  } else {
    s.position_setpoint = PositionSetpoint{s.theta_rad, 0.0f, 0.0f};  // hold where it is
    const PidInput in{s.theta_rad, 0.0f, 0.0f, s.theta_rad, s.omega_rad_s};
    pid_initialise(s.config.pid, s.pid, in, u_for_continuity(s));
  }
  s.mode = mode;
  s.ticks_since_setpoint = 0;
  return CommandResult::kOk;
}

CommandResult servo_set_position(Servo& s, const PositionSetpoint& sp) {
  if (!finite(sp.theta_rad) || !finite(sp.omega_rad_s) || !finite(sp.tau_ff_Nm))
    return CommandResult::kNotFinite;
  if (std::fabs(sp.theta_rad) > kMaxSetpointAngleRad ||
      std::fabs(sp.omega_rad_s) > kMaxSetpointVelocityRadS ||
      std::fabs(sp.tau_ff_Nm) > s.config.limits.torque_limit_Nm)
    return CommandResult::kOutOfRange;
  s.position_setpoint = sp;
  s.ticks_since_setpoint = 0;
  return CommandResult::kOk;
}

CommandResult servo_set_torque(Servo& s, float tau_Nm) {
  if (!finite(tau_Nm)) return CommandResult::kNotFinite;
  if (std::fabs(tau_Nm) > s.config.limits.torque_limit_Nm) return CommandResult::kOutOfRange;
  s.torque_setpoint_Nm = tau_Nm;
  s.ticks_since_setpoint = 0;
  return CommandResult::kOk;
}

CommandResult servo_set_jtf(Servo& s, bool enabled) {
  if (enabled == s.jtf_enabled) return CommandResult::kOk;
  // Bumpless in position mode: the integral takes over the step of the JTF term.
  if (s.mode == Mode::kPosition && s.config.pid.ki > 0.0f) {
    const float step_Nm = enabled ? -s.q_feedforward_Nm : s.q_feedforward_Nm;
    const float limit = s.config.pid.integrator_limit_Nm;
    s.pid.integral_Nm = std::fmax(-limit, std::fmin(limit, s.pid.integral_Nm + step_Nm));
  }
  s.jtf_enabled = enabled;
  return CommandResult::kOk;
}

CommandResult servo_start_autozero(Servo& s) {
  if (s.mode != Mode::kDisabled) return CommandResult::kFaulted;
  if (s.config.sensor.autozero_samples == 0) return CommandResult::kOutOfRange;
  torque_sensor_start(s.config.sensor, s.sensor);
  return CommandResult::kOk;
}

void servo_clear_faults(Servo& s) {
  ++s.clear_requests;
  // A latched fault has already disabled the servo; a healthy one keeps running. A filter state
  // that went non-finite restarts from zero (it would never recover by itself).
  for (int i = 0; i < kMaxBiquads; ++i) {
    const BiquadState& q = s.q_state;
    if (!finite(q.s1[i]) || !finite(q.s2[i]) || !finite(q.c1[i]) || !finite(q.c2[i])) {
      s.q_state = BiquadState{};
      s.q_feedforward_Nm = 0.0f;
      break;
    }
  }
  if (!finite(s.omega_rad_s)) s.omega_rad_s = 0.0f;
  if (!finite(s.pid.integral_Nm)) s.pid.integral_Nm = 0.0f;
  s.faults = 0;
}

}  // namespace jtf
