#include "sim/plant.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace jtf::sim {

Plant::Plant(const PlantConfig& config)
    : config_(config),
      bridge_(config.sensor),
      disturbance_(config.disturbance, config.max_step_s),
      noise_rng_(config.noise_seed) {
  validate(config);
  actuator_ = realise(config.actuator.num, config.actuator.den);
  n_act_ = static_cast<int>(actuator_.A.rows());
  const int n = n_act_ + 4, r = n_act_, l = n_act_ + 2;  // r: rotor angle, l: load angle
  const double J = config.rotor.inertia_kgm2, I = config.load.inertia_kgm2;
  const double k = config.sensor.stiffness_Nm_per_rad, c = config.sensor.damping_Nms_per_rad;
  const double b = config.rotor.viscous_Nms_per_rad;

  A_ = Eigen::MatrixXd::Zero(n, n);
  B_ = Eigen::MatrixXd::Zero(n, 3);
  A_.topLeftCorner(n_act_, n_act_) = actuator_.A;
  B_.topLeftCorner(n_act_, 1) = actuator_.B;
  if (!config.rotor.clamped) {
    A_(r, r + 1) = 1.0;
    // J w_r' = C_a x_a + D_a tau_Md - b w_r - k (th_r - th_L) - c (w_r - w_L) + rotor torque
    A_.block(r + 1, 0, 1, n_act_) = actuator_.C / J;
    B_(r + 1, 0) = actuator_.D(0, 0) / J;
    A_(r + 1, r) = -k / J;
    A_(r + 1, r + 1) = -(b + c) / J;
    A_(r + 1, l) = k / J;
    A_(r + 1, l + 1) = c / J;
    B_(r + 1, 1) = 1.0 / J;
  }
  // I w_L' = k (th_r - th_L) + c (w_r - w_L) + load torque
  A_(l, l + 1) = 1.0;
  A_(l + 1, r) = k / I;
  A_(l + 1, r + 1) = c / I;
  A_(l + 1, l) = -k / I;
  A_(l + 1, l + 1) = -c / I;
  B_(l + 1, 2) = 1.0 / I;

  x_ = Eigen::VectorXd::Zero(n);
  x_(r) = config.initial_theta_rad;
  x_(l) = config.initial_theta_rad;
  x_next_ = x_;
  prepare(config.max_step_s);
}

void Plant::prepare(double h_s) {
  if (h_s == prepared_h_) return;
  discrete_ = discretise_zoh(A_, B_, h_s);
  prepared_h_ = h_s;
}

void Plant::advance(double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (dt_s != advance_dt_) {  // the servo period rarely changes: keep its sub-step split
    advance_steps_ = static_cast<int>(std::ceil(dt_s / config_.max_step_s * (1.0 - 1e-9)));
    advance_dt_ = dt_s;
    prepare(dt_s / advance_steps_);
  }
  for (int i = 0; i < advance_steps_; ++i) step(prepared_h_);
}

void Plant::step(double h_s) {
  const RotorConfig& rotor = config_.rotor;
  const LoadConfig& load = config_.load;
  tau_d_ = disturbance_.next(time_s_);
  // Nonlinear torques, held over the sub-step.
  // Coulomb friction smoothed through zero: F_c w / sqrt(w^2 + v_s^2) (slope F_c / v_s at 0).
  const double w = omega_rotor_rad_s(), vs = rotor.coulomb_velocity_rad_s;
  const double coulomb = rotor.coulomb_Nm * w / std::sqrt(w * w + vs * vs);
  const double gravity_lever = load.mass_kg * config_.gravity_m_s2 * load.com_m;
  const double gravity = gravity_lever != 0.0 ? gravity_lever * std::sin(theta_load_rad()) : 0.0;
  const double u[3] = {tau_Md_, rotor.clamped ? 0.0 : -coulomb, -gravity + tau_d_};
  // x <- Ad x + Bd u, written out: at n = 6 this beats a general matrix-vector product.
  const Eigen::Index n = x_.size();
  const double* ad = discrete_.Ad.data();  // column-major
  const double* bd = discrete_.Bd.data();
  double* next = x_next_.data();
  for (Eigen::Index i = 0; i < n; ++i)
    next[i] = bd[i] * u[0] + bd[n + i] * u[1] + bd[2 * n + i] * u[2];
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = x_(j);
    const double* column = ad + j * n;
    for (Eigen::Index i = 0; i < n; ++i) next[i] += column[i] * xj;
  }
  x_.swap(x_next_);
  time_s_ += h_s;
}

double Plant::tau_motor_Nm() const {
  return (actuator_.C * x_.head(n_act_))(0) + actuator_.D(0, 0) * tau_Md_;
}

double Plant::tau_sensor_Nm() const {
  return config_.sensor.stiffness_Nm_per_rad * (theta_rotor_rad() - theta_load_rad());
}

Wrench Plant::sensor_wrench() const {
  // The link's weight acts at axial_offset_m from the sensor centre: a bending moment that
  // turns with the sensor (mx, my in the sensor frame), plus the shear force itself.
  const LoadConfig& load = config_.load;
  const double weight = load.mass_kg * config_.gravity_m_s2;
  const double th = theta_rotor_rad();
  Wrench f;
  f << weight * std::sin(th), weight * std::cos(th), 0.0,
      weight * load.axial_offset_m * std::cos(th), weight * load.axial_offset_m * std::sin(th),
      tau_sensor_Nm();
  return f;
}

std::int32_t Plant::sample_adc() { return bridge_.sample_counts(sensor_wrench(), noise_rng_); }

std::int64_t Plant::encoder_counts() const {
  const double cpr = static_cast<double>(config_.encoder_counts_per_rev);
  return static_cast<std::int64_t>(std::floor(theta_rotor_rad() / (2.0 * jtf::kPi) * cpr));
}

void Plant::set_load_state(double theta_rad, double omega_rad_s) {
  x_(n_act_ + 2) = theta_rad;
  x_(n_act_ + 3) = omega_rad_s;
}

}  // namespace jtf::sim
