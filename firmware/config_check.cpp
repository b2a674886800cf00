#include "firmware/config_check.hpp"

#include <cmath>

namespace jtf {
namespace {

ConfigStatus reject(const char* key, const char* message) { return {false, key, message}; }

bool finite(float x) { return std::isfinite(x); }

// A value that must be finite and > 0 (or >= 0 when zero_ok).
bool positive(float x, bool zero_ok = false) {
  return finite(x) && (zero_ok ? x >= 0.0f : x > 0.0f);
}

}  // namespace

ConfigStatus check_servo_config(const ServoConfig& c, BiquadCascade& q_filter_out) {
  if (!finite(c.rate_Hz) || c.rate_Hz < kMinRateHz || c.rate_Hz > kMaxRateHz)
    return reject("servo.rate_Hz", "must be between 100 and 50000 Hz");

  const TorqueSensorConfig& s = c.sensor;
  if (s.adc_bits < 8 || s.adc_bits > 24) return reject("sensor.adc_bits", "must be 8..24");
  if (!positive(s.adc_full_scale_V)) return reject("sensor.adc_full_scale_V", "must be > 0");
  if (!finite(s.sensor_gain_Nm_per_V) || s.sensor_gain_Nm_per_V == 0.0f)
    return reject("sensor.sensor_gain_Nm_per_V", "must be finite and nonzero");
  if (!finite(s.sensor_offset_Nm)) return reject("sensor.sensor_offset_Nm", "must be finite");
  if (s.autozero_samples < 0 || s.autozero_samples > 1000000)
    return reject("sensor.autozero_samples", "must be 0..1000000");
  if (!positive(s.overload_Nm)) return reject("sensor.overload_Nm", "must be > 0");
  if (!positive(s.max_rate_Nm_per_s)) return reject("sensor.max_rate_Nm_per_s", "must be > 0");
  if (!positive(s.autozero_max_velocity_rad_s))
    return reject("sensor.autozero_max_velocity_rad_s", "must be > 0");
  if (s.max_stale_ticks < 1 || s.max_stale_ticks > 1000)
    return reject("sensor.max_stale_ticks", "must be 1..1000");

  if (c.encoder.counts_per_rev < 4 || c.encoder.counts_per_rev > (std::int64_t{1} << 32))
    return reject("encoder.counts_per_rev", "must be 4..2^32");
  if (!positive(c.encoder.velocity_filter_s, true))
    return reject("encoder.velocity_filter_s", "must be >= 0");

  const PidConfig& p = c.pid;
  if (!positive(p.kp, true)) return reject("pid.kp", "must be finite and >= 0");
  if (!positive(p.ki, true)) return reject("pid.ki", "must be finite and >= 0");
  if (!positive(p.kd, true)) return reject("pid.kd", "must be finite and >= 0");
  if (!positive(p.output_limit_Nm)) return reject("pid.output_limit_Nm", "must be > 0");
  if (!positive(p.integrator_limit_Nm, true))
    return reject("pid.integrator_limit_Nm", "must be >= 0");
  if (p.anti_windup != AntiWindup::kClamp && p.anti_windup != AntiWindup::kBackCalculation)
    return reject("pid.anti_windup", "must be clamp or back_calculation");
  if (!positive(p.back_calculation_gain_per_s, true))
    return reject("pid.back_calculation_gain_per_s", "must be >= 0");

  if (!positive(c.limits.torque_limit_Nm)) return reject("limits.torque_limit_Nm", "must be > 0");
  if (!positive(c.limits.slew_limit_Nm_per_s))
    return reject("limits.slew_limit_Nm_per_s", "must be > 0");
  const LimitsConfig& l = c.limits;
  if (!finite(l.position_min_rad) || !finite(l.position_max_rad) ||
      !(l.position_min_rad < l.position_max_rad) || l.position_min_rad < -kMaxSetpointAngleRad ||
      l.position_max_rad > kMaxSetpointAngleRad)
    return reject("limits.position_min_rad", "needs min < max, both within +/-1e4 rad");
  if (!positive(l.position_margin_rad, true) || l.position_margin_rad > 10.0f)
    return reject("limits.position_margin_rad", "must be 0..10 rad");
  if (!positive(l.max_velocity_rad_s) || l.max_velocity_rad_s > kMaxSetpointVelocityRadS)
    return reject("limits.max_velocity_rad_s", "must be > 0 and <= 1000 rad/s");
  if (!positive(l.max_encoder_step_rad))
    return reject("limits.max_encoder_step_rad", "must be > 0");
  if (!positive(l.max_following_error_rad))
    return reject("limits.max_following_error_rad", "must be > 0");
  if (!positive(l.following_error_s) || l.following_error_s > 60.0f)
    return reject("limits.following_error_s", "must be > 0 and <= 60 s");
  if (!positive(l.saturation_s) || l.saturation_s > 60.0f)
    return reject("limits.saturation_s", "must be > 0 and <= 60 s");

  const SupervisorConfig& v = c.supervisor;
  if (v.safe_reaction != SafeReaction::kTorqueOff && v.safe_reaction != SafeReaction::kDampedHold)
    return reject("supervisor.safe_reaction", "must be torque_off or damped_hold");
  if (!positive(v.damped_hold_kd, true)) return reject("supervisor.damped_hold_kd", "must be >= 0");
  if (!positive(v.watchdog_timeout_s, true) || v.watchdog_timeout_s > 60.0f)
    return reject("supervisor.watchdog_timeout_s", "must be 0 (off) .. 60 s");

  BiquadCascade q;
  const FilterDesignError e =
      tustin_design(c.q_filter, static_cast<double>(c.rate_Hz), c.q_prewarp_rad_s, q);
  if (e != FilterDesignError::kOk) return reject("q_filter", to_string(e));
  q_filter_out = q;
  return {};
}

}  // namespace jtf
