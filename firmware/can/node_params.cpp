// Parameter reads and writes by index (parameters.hpp).
#include <cmath>

#include "firmware/can/joint_node.hpp"
#include "firmware/can/parameters.hpp"

namespace jtf::can {
namespace {

constexpr ParamSpec kQCoefficient{kQCoefficientBase, "q.coefficient", "", true};

float* q_coefficient(BiquadCascade& q, std::uint16_t index) {
  const int k = index - kQCoefficientBase, section = k / 5, c = k % 5;
  Biquad& b = q.section[section];
  float* const coefficients[5] = {&b.b0, &b.B1, &b.B2, &b.A1, &b.A2};  // delta form
  return coefficients[c];
}

bool is_q_coefficient(std::uint16_t index) {
  return index >= kQCoefficientBase && index < kQCoefficientBase + 5 * kMaxBiquads;
}

// A gain or limit: a copy of the config with one field changed, through servo_configure.
float* config_field(ServoConfig& c, std::uint16_t index) {
  switch (index) {
    case 0: return &c.pid.kp;
    case 1: return &c.pid.ki;
    case 2: return &c.pid.kd;
    case 3: return &c.pid.output_limit_Nm;
    case 4: return &c.pid.integrator_limit_Nm;
    case 5: return &c.limits.torque_limit_Nm;
    case 6: return &c.limits.slew_limit_Nm_per_s;
    case 7: return &c.supervisor.watchdog_timeout_s;
    case 9: return &c.supervisor.damped_hold_kd;
    case 12: return &c.sensor.sensor_gain_Nm_per_V;
    default: return nullptr;
  }
}

}  // namespace

const ParamSpec* find_param(std::uint16_t index) {
  if (is_q_coefficient(index)) return &kQCoefficient;
  for (const ParamSpec& p : kParams)
    if (p.index == index) return &p;
  return nullptr;
}

std::uint8_t joint_node_read_param(const JointNode& node, const Servo& servo,
                                   std::uint16_t index, float& value) {
  if (find_param(index) == nullptr) return static_cast<std::uint8_t>(ParamStatus::kUnknownIndex);
  if (is_q_coefficient(index)) {
    BiquadCascade q = node.pending_q;
    value = *q_coefficient(q, index);
    return 0;
  }
  ServoConfig c = servo.config;
  if (float* field = config_field(c, index)) {
    value = *field;
    return 0;
  }
  switch (index) {
    case 8: value = servo.config.supervisor.safe_reaction == SafeReaction::kDampedHold; break;
    case 10: value = node.telemetry_rate_Hz; break;
    case 11: value = node.heartbeat_rate_Hz; break;
    case 13: value = servo.sensor.sensor_offset_Nm; break;
    case 14: value = servo.config.rate_Hz; break;
    case 15: value = node.node_id; break;
    case 16: value = static_cast<float>(node.frames_accepted); break;
    case 17: value = static_cast<float>(node.frames_rejected); break;
    case 18: value = static_cast<float>(node.frames_other_nodes); break;
    case 40: value = node.pending_q.gain; break;
    case 41: value = static_cast<float>(node.pending_q.count); break;
    case 42: value = 0.0f; break;
    default: return static_cast<std::uint8_t>(ParamStatus::kUnknownIndex);
  }
  return 0;
}

std::uint8_t joint_node_write_param(JointNode& node, Servo& servo, std::uint16_t index,
                                    float value) {
  const ParamSpec* spec = find_param(index);
  if (spec == nullptr) return static_cast<std::uint8_t>(ParamStatus::kUnknownIndex);
  if (!spec->writable) return static_cast<std::uint8_t>(ParamStatus::kReadOnly);
  if (!std::isfinite(value)) return static_cast<std::uint8_t>(ParamStatus::kBadValue);
  const auto bad = static_cast<std::uint8_t>(ParamStatus::kBadValue);
  if (is_q_coefficient(index)) {
    *q_coefficient(node.pending_q, index) = value;
    return 0;
  }
  ServoConfig c = servo.config;
  if (float* field = config_field(c, index)) {
    *field = value;
    return servo_configure(servo, c).ok ? 0 : bad;
  }
  switch (index) {
    case 8:
      if (value != 0.0f && value != 1.0f) return bad;
      c.supervisor.safe_reaction = value == 1.0f ? SafeReaction::kDampedHold : SafeReaction::kTorqueOff;
      return servo_configure(servo, c).ok ? 0 : bad;
    case 10:
    case 11:
      if (!(value >= 0.0f && value <= 1000.0f && value <= servo.config.rate_Hz)) return bad;
      (index == 10 ? node.telemetry_rate_Hz : node.heartbeat_rate_Hz) = value;
      return 0;
    case 40: node.pending_q.gain = value; return 0;
    case 41:
      if (value != std::floor(value) || value < 0.0f || value > static_cast<float>(kMaxBiquads))
        return bad;
      node.pending_q.count = static_cast<int>(value);
      return 0;
    case 42:
      if (value != 1.0f) return bad;
      return servo_set_q_biquads(servo, node.pending_q) == CommandResult::kOk ? 0 : bad;
    default: return static_cast<std::uint8_t>(ParamStatus::kUnknownIndex);
  }
}

}  // namespace jtf::can
