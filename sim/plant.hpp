// The simulated joint: actuator H(s), rotor with bearing friction, the torque sensor as a
// stiff torsional spring-damper, the load (link + payload under gravity) and the dynamometer's
// disturbance torque:
//   tau_M   = H(s) tau_Md                              (actuator, state space)
//   J w_r'  = tau_M - b(w_r) - tau_s                   (rotor, eq. 5 with n = 1)
//   b(w)    = b_v w + F_c w / sqrt(w^2 + v_s^2)        (viscous + Coulomb, smooth at 0)
//   tau_s   = k_z (th_r - th_L) + c_z (w_r - w_L)      (sensor)
//   I_L w_L' = tau_s - m g l sin(th_L) + tau_d         (load)
// The linear part is discretised exactly (matrix exponential, zero-order hold), so the kHz
// sensor mode of a light load is integrated without error; friction's Coulomb part, gravity and
// the disturbance are held over each sub-step of at most max_step_s.
#pragma once
#include <Eigen/Dense>
#include <cstdint>

#include "sim/bridge.hpp"
#include "sim/disturbance.hpp"
#include "sim/plant_config.hpp"
#include "sim/random.hpp"
#include "sim/state_space.hpp"

namespace jtf::sim {

class Plant {
 public:
  explicit Plant(const PlantConfig& config);  // validates; throws std::invalid_argument

  void set_motor_command(double tau_Md_Nm) { tau_Md_ = tau_Md_Nm; }
  void advance(double dt_s);  // whole sub-steps of at most max_step_s

  double time_s() const { return time_s_; }
  double theta_rotor_rad() const { return x_(n_act_); }
  double omega_rotor_rad_s() const { return x_(n_act_ + 1); }
  double theta_load_rad() const { return x_(n_act_ + 2); }
  double omega_load_rad_s() const { return x_(n_act_ + 3); }
  double tau_motor_Nm() const;   // actuator output tau_M
  double tau_sensor_Nm() const;  // elastic torque k_z (th_r - th_L): what the gauges see
  double tau_disturbance_Nm() const { return tau_d_; }

  Wrench sensor_wrench() const;  // f on the sensor: torsion and the link's bending
  const Bridge& bridge() const { return bridge_; }
  std::int32_t sample_adc();            // one bridge conversion (with noise)
  std::int64_t encoder_counts() const;  // rotor encoder, floor-quantised

  // Sets the twist/velocity of the state directly (test rigs: an initial twist, a hammer).
  void set_load_state(double theta_rad, double omega_rad_s);

 private:
  void prepare(double h_s);
  void step(double h_s);

  PlantConfig config_;
  StateSpace actuator_;
  int n_act_ = 0;
  Eigen::MatrixXd A_, B_;  // continuous linear part; inputs [tau_Md, rotor torque, load torque]
  Discrete discrete_;
  double prepared_h_ = -1.0;
  double advance_dt_ = -1.0;  // the last advance() period and its number of sub-steps
  int advance_steps_ = 0;
  Eigen::VectorXd x_, x_next_;
  double tau_Md_ = 0.0, tau_d_ = 0.0, time_s_ = 0.0;
  Bridge bridge_;
  Disturbance disturbance_;
  Rng noise_rng_;
};

}  // namespace jtf::sim
