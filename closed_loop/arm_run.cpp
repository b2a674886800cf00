#include "closed_loop/arm_run.hpp"

#include <algorithm>
#include <cmath>

#include "common/input_error.hpp"
#include "sim/arm/arm.hpp"
#include "sim/random.hpp"

namespace jtf::closed_loop {
namespace {

using arm_control::ArmMeasurement;
using arm_control::ArmReference;
using arm_control::Param;
using arm_control::Params;
using arm_control::RotorModel;
using arm_control::Vec;

ArmReference reference_at(double t, int n, double A) {
  ArmReference r{Vec(n), Vec(n), Vec(n)};
  for (int i = 0; i < n; ++i) {
    const double theta0 = i % 2 == 0 ? 0.3 : -0.6;
    const double w1 = 1.0 + 0.37 * i, w2 = 2.7 * w1, A2 = A / 3.0;
    r.theta_rad(i) = theta0 + A * (1.0 - std::cos(w1 * t)) + A2 * (1.0 - std::cos(w2 * t));
    r.theta_dot_rad_s(i) = A * w1 * std::sin(w1 * t) + A2 * w2 * std::sin(w2 * t);
    r.theta_ddot_rad_s2(i) = A * w1 * w1 * std::cos(w1 * t) + A2 * w2 * w2 * std::cos(w2 * t);
  }
  return r;
}

void check_options(const ArmRunOptions& o) {
  const auto bad = [](const char* key, const char* why) {
    throw InputError(std::string(key) + ": " + why);
  };
  if (!(o.seconds >= 0.01 && o.seconds <= 3600.0)) bad("--seconds", "must be in [0.01, 3600] s");
  if (!(o.control_rate_Hz >= 10.0 && o.control_rate_Hz <= 1.0e5))
    bad("--rate", "must be in [10, 1e5] Hz");
  if (!(o.gain_error >= 0.0 && o.gain_error <= 0.9)) bad("--gain-error", "must be in [0, 0.9]");
  if (!(o.offset_error_Nm >= 0.0 && o.offset_error_Nm <= 100.0))
    bad("--offset-error", "must be in [0, 100] N·m");
  if (!(o.adaptive.alpha_bar > 0.0 && std::isfinite(o.adaptive.alpha_bar)))
    bad("--alpha-bar", "must be finite and > 0");
  if (!std::isnan(o.alpha_hat0) && !(std::abs(o.alpha_hat0) <= 10.0))
    bad("--alpha-hat0", "must be within [-10, 10]");
  if (!(std::abs(o.initial_error_rad) <= 1.0)) bad("initial_error_rad", "must be within 1 rad");
  if (!(o.payload_step_kg >= 0.0 && o.payload_step_kg <= 1000.0))
    bad("--payload-step", "must be in [0, 1000] kg");
  for (double f : o.tip_force_N)
    if (!(std::abs(f) <= 1.0e4)) bad("--tip-force", "each component within 1e4 N");
}

}  // namespace

arm_control::RotorModel rotor_model_of(const sim::ArmConfig& c) {
  const int n = static_cast<int>(c.joints.size());
  arm_control::RotorModel m;
  m.twist_rad.resize(n);
  m.gear_ratio.resize(n);
  m.rotor_inertia_kgm2.resize(n);
  m.viscous_Nms_per_rad.resize(n);
  m.coulomb_Nm.resize(n);
  for (int i = 0; i < n; ++i) {
    const sim::ArmJointConfig& j = c.joints[static_cast<std::size_t>(i)];
    m.twist_rad(i) = j.twist_rad;
    m.gear_ratio(i) = j.gear_ratio;
    m.rotor_inertia_kgm2(i) = j.rotor_inertia_kgm2;
    m.viscous_Nms_per_rad(i) = j.viscous_Nms_per_rad;
    m.coulomb_Nm(i) = j.coulomb_Nm;
  }
  m.coulomb_velocity_rad_s = c.coulomb_velocity_rad_s;
  return m;
}

ArmRunResult run_arm(const sim::ArmConfig& arm_config, const ArmRunOptions& o) {
  check_options(o);
  sim::validate(arm_config);
  const int n = static_cast<int>(arm_config.joints.size());
  // The sensors' true gains and offsets (eq. 12: tau_J = alpha tau_S + beta).
  sim::ArmConfig c = arm_config;
  sim::Rng rng(o.seed);
  for (auto& j : c.joints) {
    const double u_gain = 2.0 * rng.uniform() - 1.0, u_offset = 2.0 * rng.uniform() - 1.0;
    j.sensor_gain *= 1.0 + o.gain_error * u_gain;
    j.sensor_offset_V += sim::kNominalSensorGain_V_per_Nm * o.offset_error_Nm * u_offset;
  }
  Vec alpha_true(n), beta_true(n);
  for (int i = 0; i < n; ++i) {
    const sim::ArmJointConfig& j = c.joints[static_cast<std::size_t>(i)];
    alpha_true(i) = sim::kNominalSensorGain_V_per_Nm / j.sensor_gain;
    beta_true(i) = 0.0 - j.sensor_offset_V / j.sensor_gain;  // 0, not -0, for no offset
  }
  const RotorModel model = rotor_model_of(c);
  const arm_control::SensorCalibration nominal{Vec::Ones(n), Vec::Zero(n)};
  Params rho_hat0 = arm_control::rotor_parameters(model, nominal.alpha, nominal.beta_Nm);
  const double alpha_hat0 = std::isnan(o.alpha_hat0) ? 1.0 / (1.0 + o.gain_error) : o.alpha_hat0;
  for (int i = 0; i < n; ++i) rho_hat0(param_index(i, Param::kAlpha)) = alpha_hat0;
  const Params rho_true = arm_control::rotor_parameters(model, alpha_true, beta_true);
  arm_control::AdaptiveJtf adaptive(model, o.adaptive, rho_hat0);
  const Params gamma = adaptive.gamma();

  sim::Arm arm(c);
  // At rest with the rotors (what the encoders read) on theta_d(0): the links hang g(q) / k_z
  // below them (a contraction by |dg/dq| / k_z ~ 1e-3: five iterations reach rounding).
  const Eigen::VectorXd theta0 = reference_at(0.0, n, o.amplitude_rad).theta_rad +
                                 Eigen::VectorXd::Constant(n, o.initial_error_rad);
  Eigen::VectorXd q0 = theta0;
  for (int it = 0; it < 5; ++it) q0 = theta0 - arm.link_gravity(q0) / c.sensor_stiffness_Nm_per_rad;
  arm.set_rest(q0);
  const double dt = 1.0 / o.control_rate_Hz;
  const auto ticks = static_cast<std::int64_t>(std::llround(o.seconds * o.control_rate_Hz));
  const std::int64_t final_from = ticks - ticks / 10;

  ArmRunResult res;
  std::vector<double> sum_sq(static_cast<std::size_t>(n), 0.0), final_sq = sum_sq;
  bool saturated = false, disturbed = false;
  const bool has_disturbance = o.payload_step_kg != 0.0 || o.tip_force_N[0] != 0.0 ||
                               o.tip_force_N[1] != 0.0 || o.tip_force_N[2] != 0.0;
  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (has_disturbance && !disturbed && t >= o.disturbance_start_s) {
      arm.set_payload_kg(c.payload_kg + o.payload_step_kg);
      arm.set_tip_force(Eigen::Vector3d(o.tip_force_N[0], o.tip_force_N[1], o.tip_force_N[2]));
      disturbed = true;
    }
    const ArmReference r = reference_at(t, n, o.amplitude_rad);
    const ArmMeasurement y{arm.theta_rad(), arm.theta_dot_rad_s(),
                           arm.sensor_output_V() / sim::kNominalSensorGain_V_per_Nm};
    if (!y.theta_rad.allFinite() || !y.theta_dot_rad_s.allFinite() || !y.tau_S_Nm.allFinite()) {
      res.faults.push_back("not_finite");
      break;
    }
    if (o.record_storage && o.controller == ArmControllerKind::kAdaptive) {
      // eq. 19 with the true M_R = T^T J T and rho~ = rho_hat - rho
      const arm_control::RotorTerms tt =
          arm_control::rotor_terms(model, y.theta_rad, y.theta_dot_rad_s);
      const Vec s = y.theta_dot_rad_s - r.theta_dot_rad_s +
                    o.adaptive.Lambda_per_s * (y.theta_rad - r.theta_rad);
      const Vec Ts = tt.T * s;
      const Params rho_err = adaptive.rho_hat() - rho_true;
      res.storage_J.push_back(0.5 * Ts.dot(tt.J.cwiseProduct(Ts)) +
                              0.5 * rho_err.dot(rho_err.cwiseQuotient(gamma)));
    }
    Vec tau_M(n);
    switch (o.controller) {
      case ArmControllerKind::kPd: tau_M = arm_control::pd_control(o.pd, y, r); break;
      case ArmControllerKind::kJtf:
        tau_M = arm_control::jtf_inverse_dynamics(model, nominal, o.jtf, y, r);
        break;
      case ArmControllerKind::kAdaptive: tau_M = adaptive.step(y, r, dt); break;
    }
    if (!tau_M.allFinite()) {
      res.faults.push_back("not_finite");
      break;
    }
    for (int i = 0; i < n; ++i) {
      res.max_tau_M_Nm = std::max(res.max_tau_M_Nm, std::abs(tau_M(i)));
      if (std::abs(tau_M(i)) > o.torque_limit_Nm) saturated = true;
      tau_M(i) = std::clamp(tau_M(i), -o.torque_limit_Nm, o.torque_limit_Nm);
    }
    if (o.controller == ArmControllerKind::kAdaptive)
      for (int i = 0; i < n; ++i)
        res.max_alpha_hat_ratio = std::max(
            res.max_alpha_hat_ratio,
            std::abs(adaptive.rho_hat()(param_index(i, Param::kAlpha))) / o.adaptive.alpha_bar);
    for (int i = 0; i < n; ++i) {
      const double e = r.theta_rad(i) - y.theta_rad(i);
      sum_sq[static_cast<std::size_t>(i)] += e * e;
      if (k >= final_from) final_sq[static_cast<std::size_t>(i)] += e * e;
    }
    if (o.trace_every > 0 && k % o.trace_every == 0) {
      ArmTraceRow row;
      row.t_s = t;
      for (int i = 0; i < n; ++i) {
        row.theta_d_rad.push_back(r.theta_rad(i));
        row.theta_rad.push_back(y.theta_rad(i));
        row.tau_M_Nm.push_back(tau_M(i));
        row.alpha_hat.push_back(o.controller == ArmControllerKind::kAdaptive
                                    ? adaptive.rho_hat()(param_index(i, Param::kAlpha))
                                    : 1.0);
      }
      res.trace.push_back(std::move(row));
    }
    arm.set_motor_torques(Eigen::VectorXd(tau_M));
    arm.advance(dt);
    ++res.ticks;
  }
  if (saturated) res.faults.push_back("torque_limit");
  const double final_ticks = static_cast<double>(std::max<std::int64_t>(1, res.ticks - final_from));
  for (int i = 0; i < n; ++i) {
    res.rms_error_rad.push_back(
        std::sqrt(sum_sq[static_cast<std::size_t>(i)] /
                  static_cast<double>(std::max<std::int64_t>(1, res.ticks))));
    res.final_error_rad.push_back(std::sqrt(final_sq[static_cast<std::size_t>(i)] / final_ticks));
  }
  const Params& rho_used =
      o.controller == ArmControllerKind::kAdaptive ? adaptive.rho_hat() : rho_hat0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < arm_control::kParamsPerJoint; ++k) {
      const auto p = static_cast<Param>(k);
      res.params.push_back({i, arm_control::param_name(p), rho_used(param_index(i, p)),
                            rho_true(param_index(i, p))});
    }
  return res;
}

}  // namespace jtf::closed_loop
