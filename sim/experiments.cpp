#include "sim/experiments.hpp"

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hal/sim/sim_joint.hpp"

namespace jtf::sim {
namespace {

using hal::sim::SimJoint;

constexpr double kPi = 3.14159265358979323846;

// Running RMS / max of the tracking error and RMS of tau_J over the scored window.
struct Score {
  double sum_e2 = 0, max_e = 0, sum_tau2 = 0;
  std::uint64_t n = 0;
  void add(double error, double tau_joint) {
    sum_e2 += error * error;
    max_e = std::fmax(max_e, std::fabs(error));
    sum_tau2 += tau_joint * tau_joint;
    ++n;
  }
  void store(ExperimentResult& r) const {
    r.rms_error_rad = n ? std::sqrt(sum_e2 / static_cast<double>(n)) : 0.0;
    r.max_error_rad = max_e;
    r.rms_tau_joint_Nm = n ? std::sqrt(sum_tau2 / static_cast<double>(n)) : 0.0;
  }
};

// Records the trace at <= 1 kHz.
struct Recorder {
  int every = 1, count = 0;
  explicit Recorder(float rate_Hz) : every(std::max(1, static_cast<int>(rate_Hz / 1000.0f))) {}
  void add(ExperimentResult& r, const SimJoint& j, double theta_ref) {
    if (count++ % every != 0) return;
    r.trace.push_back({j.time_s(), theta_ref, static_cast<double>(j.servo.theta_rad),
                       static_cast<double>(j.servo.sensor.tau_joint_Nm),
                       static_cast<double>(j.servo.tau_motor_cmd_Nm),
                       j.plant.tau_disturbance_Nm()});
  }
};

// The dynamometer rig: the load is the hydraulic motor's coupling, no gravity, no payload.
PlantConfig dynamometer_plant(const RigConfig& rig) {
  PlantConfig p = rig.plant;
  p.load.inertia_kgm2 = rig.dynamometer_inertia_kgm2;
  p.load.mass_kg = 0.0;
  return p;
}

// Start-up as on the rig: auto-zero with the motor off, then position mode holding theta = 0.
void start(SimJoint& joint) {
  joint.run_autozero();
  if (servo_set_mode(joint.servo, Mode::kPosition) != CommandResult::kOk)
    throw ConfigError("servo refused position mode after the auto-zero");
}

// The host's trajectory generator: theta_d, its velocity, and as torque feedforward the rotor
// part of eq. 10's inverse dynamics, J theta_d'' + b theta_d' with the rotor's own inertia and
// viscous friction (the motor's data sheet). The link is never modelled: that is JTF's job.
void command(SimJoint& joint, const RigConfig& rig, double theta_ref, double omega_ref,
             double alpha_ref) {
  const double tau_ff = rig.plant.rotor.inertia_kgm2 * alpha_ref +
                        rig.plant.rotor.viscous_Nms_per_rad * omega_ref;
  servo_set_position(joint.servo, {static_cast<float>(theta_ref), static_cast<float>(omega_ref),
                                   static_cast<float>(tau_ff)});
}

double autozero_seconds(const ServoConfig& servo) {
  return static_cast<double>(servo.sensor.autozero_samples + 1) /
         static_cast<double>(servo.rate_Hz);
}

int ticks_for(const SimJoint& j, double seconds) {
  return static_cast<int>(std::lround(seconds * static_cast<double>(j.servo.config.rate_Hz)));
}

ExperimentResult run_disturbance(const RigConfig& rig, const ExperimentOptions& o) {
  ExperimentResult r;
  PlantConfig plant = dynamometer_plant(rig);
  plant.disturbance.kind = DisturbanceKind::kRandom;
  if (o.seed) plant.disturbance.seed = *o.seed;
  plant.disturbance.start_s = autozero_seconds(rig.servo);  // the dynamometer starts after it
  SimJoint joint(plant, rig.servo);
  start(joint);
  const double seconds = o.seconds > 0 ? o.seconds : 20.0;
  const double ramp_rad_s = 0.2;  // the ramp reference of Fig. 10
  const double t0 = joint.time_s();
  Score score;
  Recorder rec(joint.servo.config.rate_Hz);
  for (int k = 0, n = ticks_for(joint, seconds); k < n; ++k) {
    const double theta_ref = ramp_rad_s * (joint.time_s() - t0);
    command(joint, rig, theta_ref, ramp_rad_s, 0.0);
    joint.tick();
    r.faults |= joint.servo.faults;
    score.add(theta_ref - joint.servo.theta_rad, joint.servo.sensor.tau_joint_Nm);
    rec.add(r, joint, theta_ref);
  }
  score.store(r);
  r.ticks = joint.servo.ticks;
  return r;
}

ExperimentResult run_payload(const RigConfig& rig, const ExperimentOptions& o) {
  ExperimentResult r;
  PlantConfig plant = rig.plant;
  plant.disturbance.kind = DisturbanceKind::kNone;
  SimJoint joint(plant, rig.servo);
  start(joint);
  Recorder rec(joint.servo.config.rate_Hz);
  // Approach the trajectory's start, pi/4, by a quintic over 2 s and hold 1 s (not scored).
  const double amplitude = kPi / 4.0, t_move = 2.0, t_hold = 1.0;
  const double t0 = joint.time_s();
  for (int k = 0, n = ticks_for(joint, t_move + t_hold); k < n; ++k) {
    const double s = std::fmin(1.0, (joint.time_s() - t0) / t_move);
    const double shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    const double rate = s < 1.0 ? 30.0 * s * s * (1.0 - s) * (1.0 - s) / t_move : 0.0;
    const double accel =
        s < 1.0 ? 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (t_move * t_move) : 0.0;
    command(joint, rig, amplitude * shape, amplitude * rate, amplitude * accel);
    joint.tick();
    r.faults |= joint.servo.faults;
    rec.add(r, joint, amplitude * shape);
  }
  // The chapter's trajectory theta_d = (pi/4) cos(pi t / 3), with its velocity feedforward.
  const double seconds = o.seconds > 0 ? o.seconds : 12.0;
  const double w = kPi / 3.0, t1 = joint.time_s();
  Score score;
  for (int k = 0, n = ticks_for(joint, seconds); k < n; ++k) {
    const double t = joint.time_s() - t1;
    const double theta_ref = amplitude * std::cos(w * t);
    command(joint, rig, theta_ref, -amplitude * w * std::sin(w * t), -w * w * theta_ref);
    joint.tick();
    r.faults |= joint.servo.faults;
    score.add(theta_ref - joint.servo.theta_rad, joint.servo.sensor.tau_joint_Nm);
    rec.add(r, joint, theta_ref);
  }
  score.store(r);
  r.ticks = joint.servo.ticks;
  return r;
}

// Sine dwell at w: the dynamometer applies amplitude sin(w t); after settling, the Fourier
// coefficients of theta and tau_J at w over whole periods give |theta / tau_J|(j w).
ExperimentResult run_sensitivity(const RigConfig& rig, const ExperimentOptions& o) {
  ExperimentResult r;
  Score score;
  for (double w : o.freqs_rad_s) {
    if (!(std::isfinite(w) && w > 0.0)) throw ConfigError("--freqs: each must be > 0 rad/s");
    PlantConfig plant = dynamometer_plant(rig);
    plant.disturbance.kind = DisturbanceKind::kSine;
    plant.disturbance.frequency_rad_s = w;
    plant.disturbance.start_s = autozero_seconds(rig.servo);
    SimJoint joint(plant, rig.servo);
    start(joint);
    const double period = 2.0 * kPi / w;
    const double settle = std::fmax(o.seconds > 0 ? o.seconds : 8.0, 3.0 * period);
    const double measure = period * std::ceil(std::fmax(4.0, 2.0 * period) / period);
    Recorder rec(joint.servo.config.rate_Hz);
    for (int k = 0, n = ticks_for(joint, settle); k < n; ++k) {
      command(joint, rig, 0.0, 0.0, 0.0);
      joint.tick();
      r.faults |= joint.servo.faults;
    }
    std::complex<double> theta_w = 0.0, tau_w = 0.0;
    const double t_start = joint.time_s();
    for (int k = 0, n = ticks_for(joint, measure); k < n; ++k) {
      command(joint, rig, 0.0, 0.0, 0.0);
      joint.tick();
      r.faults |= joint.servo.faults;
      const std::complex<double> e = std::polar(1.0, -w * (joint.time_s() - t_start));
      theta_w += static_cast<double>(joint.servo.theta_rad) * e;
      tau_w += static_cast<double>(joint.servo.sensor.tau_joint_Nm) * e;
      score.add(-joint.servo.theta_rad, joint.servo.sensor.tau_joint_Nm);
      rec.add(r, joint, 0.0);
    }
    r.freq_rad_s.push_back(w);
    r.magnitude_rad_per_Nm.push_back(std::abs(theta_w) / std::abs(tau_w));
    r.ticks += joint.servo.ticks;
  }
  score.store(r);
  return r;
}

void append_list(std::ostringstream& out, const char* key, const std::vector<double>& v) {
  out << ", \"" << key << "\": [";
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << "]";
}

}  // namespace

ExperimentResult run_experiment(const std::string& name, const RigConfig& rig,
                                const ExperimentOptions& options) {
  if (!(std::isfinite(options.seconds) && options.seconds >= 0.0 && options.seconds <= 3600.0))
    throw ConfigError("--seconds: must be in [0, 3600]");
  ExperimentResult r;
  if (name == "disturbance") r = run_disturbance(rig, options);
  else if (name == "payload") r = run_payload(rig, options);
  else if (name == "sensitivity") r = run_sensitivity(rig, options);
  else throw ConfigError("unknown experiment '" + name + "' (disturbance, payload, sensitivity)");
  r.experiment = name;
  return r;
}

std::string to_json(const ExperimentResult& r) {
  std::ostringstream out;
  out.precision(9);
  out << "{\"experiment\": \"" << r.experiment << "\", \"rms_error_rad\": " << r.rms_error_rad
      << ", \"max_error_rad\": " << r.max_error_rad
      << ", \"rms_tau_joint_Nm\": " << r.rms_tau_joint_Nm << ", \"ticks\": " << r.ticks
      << ", \"faults\": " << r.faults;
  if (!r.freq_rad_s.empty()) {
    append_list(out, "freq_rad_s", r.freq_rad_s);
    append_list(out, "magnitude_rad_per_Nm", r.magnitude_rad_per_Nm);
  }
  out << "}";
  return out.str();
}

void write_csv(const ExperimentResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path + ": cannot write");
  out.precision(9);
  out << "t,theta_ref,theta,tau_joint,tau_motor_cmd,tau_disturbance\n";
  for (const TraceRow& row : r.trace)
    out << row.t << ',' << row.theta_ref << ',' << row.theta << ',' << row.tau_joint << ','
        << row.tau_motor_cmd << ',' << row.tau_disturbance << '\n';
}

}  // namespace jtf::sim
