#include "tools/autotune/can_autotune.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "firmware/can/parameters.hpp"
#include "firmware/can/protocol.hpp"
#include "hal/linux/socketcan.hpp"
#include "tools/lib/input_error.hpp"

namespace jtf::tools {
namespace {

using namespace jtf::can;
using Clock = std::chrono::steady_clock;

const FieldSpec& field(Function f, int i) { return find_frame(static_cast<std::uint8_t>(f))->fields[i]; }

// The robot-bus conversation with one joint.
class JointLink {
 public:
  JointLink(const CanAutotuneOptions& o) : node_(o.node), timeout_s_(o.timeout_s) {
    std::string error;
    const hal::linux_can::CanFilter only_node{static_cast<std::uint32_t>(o.node), 0x3Fu};
    if (!bus_.open(o.interface, &only_node, 1, error)) throw InputError("--can: " + error);
  }
  ~JointLink() { command(Function::kSetMode, {0}); }  // leave it disabled

  void command(Function f, std::initializer_list<std::uint8_t> bytes) {
    hal::CanFrame frame = frame_for(f);
    std::copy(bytes.begin(), bytes.end(), frame.data);
    bus_.send(frame);
  }
  void position(float theta) {
    hal::CanFrame frame = frame_for(Function::kPositionSetpoint);
    encode_field(field(Function::kPositionSetpoint, 0), theta, frame.data);
    bus_.send(frame);
  }
  float write(std::uint16_t index, float value) { return transact(Function::kParamWrite, index, value); }
  float read(std::uint16_t index) { return transact(Function::kParamRead, index, 0.0f); }

  // `seconds` of telemetry: theta from TELEMETRY_MOTION, tau_J from the TELEMETRY_TORQUE that
  // follows it; t from the sample count at the telemetry rate.
  ident::RunSeries record(double seconds, double rate_Hz, const std::string& name) {
    drain();
    ident::RunSeries run;
    run.name = name;
    const std::size_t samples = static_cast<std::size_t>(seconds * rate_Hz);
    bool have_theta = false;
    double theta = 0.0;
    auto last_frame = Clock::now();
    hal::CanFrame in;
    while (run.t.size() < samples) {
      if (bus_.receive(in) != hal::CanStatus::kOk) {
        if (Clock::now() - last_frame > std::chrono::duration<double>(timeout_s_))
          throw InputError("node " + std::to_string(node_) + ": telemetry stopped while recording " + name);
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      last_frame = Clock::now();
      const auto f = static_cast<Function>(function_of(in.id));
      if (f == Function::kTelemetryMotion && in.dlc == 8) {
        theta = decode_field(field(f, 0), in.data);
        have_theta = true;
      } else if (f == Function::kTelemetryTorque && in.dlc == 8 && have_theta) {
        run.t.push_back(static_cast<double>(run.t.size()) / rate_Hz);
        run.theta_ref.push_back(0.0);
        run.theta.push_back(theta);
        run.tau_joint.push_back(decode_field(field(f, 0), in.data));
        have_theta = false;
      }
    }
    return run;
  }

 private:
  hal::CanFrame frame_for(Function f) const {
    hal::CanFrame frame;
    frame.id = can_id(f, static_cast<std::uint8_t>(node_));
    frame.dlc = find_frame(static_cast<std::uint8_t>(f))->length;
    return frame;
  }
  void drain() {
    hal::CanFrame in;
    while (bus_.receive(in) == hal::CanStatus::kOk) {
    }
  }
  float transact(Function f, std::uint16_t index, float value) {
    drain();
    hal::CanFrame frame = frame_for(f);
    encode_field(field(f, 0), index, frame.data);
    if (f == Function::kParamWrite) encode_field(field(f, 1), value, frame.data);
    bus_.send(frame);
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s_);
    hal::CanFrame in;
    while (Clock::now() < deadline) {
      if (bus_.receive(in) != hal::CanStatus::kOk) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      if (static_cast<Function>(function_of(in.id)) != Function::kParamAck || in.dlc != 7 ||
          static_cast<std::uint16_t>(decode_field(field(Function::kParamAck, 0), in.data)) != index)
        continue;
      const int status = static_cast<int>(decode_field(field(Function::kParamAck, 1), in.data));
      if (status != 0)
        throw InputError("node " + std::to_string(node_) + " refused parameter " +
                         std::to_string(index) + " (status " + std::to_string(status) + ")");
      return decode_field(field(Function::kParamAck, 2), in.data);
    }
    throw InputError("node " + std::to_string(node_) + " did not answer (parameter " +
                     std::to_string(index) + ")");
  }

  hal::linux_can::SocketCan bus_;
  int node_;
  double timeout_s_;
};

double rms_about_mean(const std::vector<double>& x) {
  double mean = 0.0, sum = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  for (double v : x) sum += (v - mean) * (v - mean);
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

// Q in force on the joint: pending cascade (indices parameters.hpp), then q.commit.
void write_q(JointLink& link, const BiquadCascade& q) {
  for (int s = 0; s < q.count; ++s) {
    const Biquad& b = q.section[s];
    const float values[5] = {b.b0, b.B1, b.B2, b.A1, b.A2};
    for (int c = 0; c < 5; ++c)
      link.write(static_cast<std::uint16_t>(kQCoefficientBase + 5 * s + c), values[c]);
  }
  link.write(40, q.gain);
  link.write(41, static_cast<float>(q.count));
  link.write(42, 1.0f);
}

}  // namespace

CanAutotuneResult autotune_over_can(const CanAutotuneOptions& o) {
  CanAutotuneResult r;
  JointLink link(o);
  const double servo_rate = link.read(14);
  r.telemetry_rate_Hz = link.write(10, static_cast<float>(std::fmin(1000.0, servo_rate)));
  // Hold where the joint is, in position mode, JTF on (Q itself decides).
  link.command(Function::kClearFaults, {});
  link.command(Function::kJtf, {1});
  link.command(Function::kSetMode, {3});
  link.command(Function::kSetMode, {1});
  BiquadCascade q0;  // Q = 0: no section, gain 0
  write_q(link, q0);
  const ident::RunSeries run0 = link.record(o.seconds, r.telemetry_rate_Hz, "Q = 0 run");
  BiquadCascade q1;
  q1.gain = 1.0f;  // Q = 1
  write_q(link, q1);
  const ident::RunSeries run1 = link.record(o.seconds, r.telemetry_rate_Hz, "Q = 1 run");
  ident::IdentOptions io;
  io.order_h = o.order_h;
  io.order_g = o.order_g;
  io.max_h_std = o.max_h_std;
  r.identified = ident::identify(run0, run1, io);
  r.spec.h = r.identified.fit_h.tf;
  r.spec.w1 = w1_from_compliance(r.identified.fit_g.tf);
  r.spec.w1_from_g = true;
  r.spec.rate_Hz = servo_rate;
  r.design = design_q(r.spec);  // includes the Tustin cascade at the joint's rate
  write_q(link, r.design.sos);
  const ident::RunSeries run2 = link.record(o.seconds, r.telemetry_rate_Hz, "designed-Q run");
  r.rms_theta_q0 = rms_about_mean(run0.theta);
  r.rms_theta_q1 = rms_about_mean(run1.theta);
  r.rms_theta_designed = rms_about_mean(run2.theta);
  return r;
}

std::string can_autotune_json(const CanAutotuneResult& r) {
  std::ostringstream out;
  out.precision(9);
  out << "{\"over\": \"can\", \"H\": " << to_json(r.identified.fit_h.tf)
      << ", \"G\": " << to_json(r.identified.fit_g.tf)
      << ", \"h_dc_gain\": " << r.identified.fit_h.dc_gain << ", \"gamma\": " << r.design.hinf.gamma
      << ", \"q\": " << to_json(r.design.q) << ", \"telemetry_rate_Hz\": " << r.telemetry_rate_Hz
      << ", \"rms_theta_rad\": {\"q0\": " << r.rms_theta_q0 << ", \"q1\": " << r.rms_theta_q1
      << ", \"designed\": " << r.rms_theta_designed << "}"
      << ", \"designed_beats_q1\": " << (r.rms_theta_designed < r.rms_theta_q1 ? "true" : "false")
      << "}";
  return out.str();
}

}  // namespace jtf::tools
