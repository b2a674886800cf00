// Parameter reads and writes by index (parameters.hpp).
#include <cmath>

#include "firmware/can/joint_node.hpp"
#include "firmware/can/parameters.hpp"

namespace jtf::can {
namespace {

// The periodic frames of these rates and this telemetry format fit the robot bus
// (robot_bus_load within kMaxBusLoad).
bool fits_bus(const JointNode& node, float telemetry_Hz, float heartbeat_Hz,
              TelemetryFormat format) {
  return robot_bus_load(telemetry_Hz, heartbeat_Hz, node.bus_bitrate_bps, format).load <=
         kMaxBusLoad;
}

constexpr ParamSpec kQCoefficient{Param::kQCoefficients, "q.coefficient", "", true};

float* q_coefficient(BiquadCascade& q, const QCoefficientAt& at) {
  Biquad& b = q.section[at.section];
  switch (at.coefficient) {  // delta form
    case QCoefficient::kB0: return &b.b0;
    case QCoefficient::kB1: return &b.B1;
    case QCoefficient::kB2: return &b.B2;
    case QCoefficient::kA1: return &b.A1;
    case QCoefficient::kA2: return &b.A2;
  }
  return &b.b0;
}

// A gain or limit: a copy of the config with one field changed, through servo_configure.
float* config_field(ServoConfig& c, Param p) {
  switch (p) {
    case Param::kPidKp: return &c.pid.kp;
    case Param::kPidKi: return &c.pid.ki;
    case Param::kPidKd: return &c.pid.kd;
    case Param::kPidOutputLimit: return &c.pid.output_limit_Nm;
    case Param::kPidIntegratorLimit: return &c.pid.integrator_limit_Nm;
    case Param::kTorqueLimit: return &c.limits.torque_limit_Nm;
    case Param::kSlewLimit: return &c.limits.slew_limit_Nm_per_s;
    case Param::kWatchdogTimeout: return &c.supervisor.watchdog_timeout_s;
    case Param::kDampedHoldKd: return &c.supervisor.damped_hold_kd;
    case Param::kSensorGain: return &c.sensor.sensor_gain_Nm_per_V;
    default: return nullptr;
  }
}

float safe_reaction_value(SafeReaction r) {
  return static_cast<float>(r == SafeReaction::kDampedHold ? SafeReactionValue::kDampedHold
                                                           : SafeReactionValue::kTorqueOff);
}

}  // namespace

const ParamSpec* find_param(Param p) {
  if (is_q_coefficient(p)) return &kQCoefficient;
  for (const ParamSpec& spec : kParams)
    if (spec.param == p) return &spec;
  return nullptr;
}

const char* to_string(Param p) {
  const ParamSpec* spec = find_param(p);
  return spec ? spec->name : "unknown";
}

const char* to_string(QCoefficient c) {
  switch (c) {
    case QCoefficient::kB0: return "b0";
    case QCoefficient::kB1: return "B1";
    case QCoefficient::kB2: return "B2";
    case QCoefficient::kA1: return "A1";
    case QCoefficient::kA2: return "A2";
  }
  return "unknown";
}

ParamStatus joint_node_read_param(const JointNode& node, const Servo& servo, Param p,
                                  float& value) {
  if (find_param(p) == nullptr) return ParamStatus::kUnknownIndex;
  QCoefficientAt at;
  if (find_q_coefficient(p, at)) {
    BiquadCascade q = node.pending_q;
    value = *q_coefficient(q, at);
    return ParamStatus::kOk;
  }
  ServoConfig c = servo.config;
  if (float* field = config_field(c, p)) {
    value = *field;
    return ParamStatus::kOk;
  }
  switch (p) {
    case Param::kSafeReaction:
      value = safe_reaction_value(servo.config.supervisor.safe_reaction);
      break;
    case Param::kTelemetryRate: value = node.telemetry_rate_Hz; break;
    case Param::kHeartbeatRate: value = node.heartbeat_rate_Hz; break;
    case Param::kTelemetryFormat: value = static_cast<float>(node.telemetry_format); break;
    case Param::kSensorOffset: value = servo.sensor.sensor_offset_Nm; break;
    case Param::kServoRate: value = servo.config.rate_Hz; break;
    case Param::kNodeId: value = node.node_id; break;
    case Param::kFramesAccepted: value = static_cast<float>(node.frames_accepted); break;
    case Param::kFramesRejected: value = static_cast<float>(node.frames_rejected); break;
    case Param::kFramesOtherNodes: value = static_cast<float>(node.frames_other_nodes); break;
    case Param::kQGain: value = node.pending_q.gain; break;
    case Param::kQCount: value = static_cast<float>(node.pending_q.count); break;
    case Param::kQCommit: value = 0.0f; break;
    default: return ParamStatus::kUnknownIndex;
  }
  return ParamStatus::kOk;
}

ParamStatus joint_node_write_param(JointNode& node, Servo& servo, Param p, float value) {
  const ParamSpec* spec = find_param(p);
  if (spec == nullptr) return ParamStatus::kUnknownIndex;
  if (!spec->writable) return ParamStatus::kReadOnly;
  if (!std::isfinite(value)) return ParamStatus::kBadValue;
  QCoefficientAt at;
  const bool coefficient = find_q_coefficient(p, at);
  if (coefficient ? std::fabs(value) > kMaxQCoefficient : (value < spec->min || value > spec->max))
    return ParamStatus::kBadValue;  // outside the table's range
  const auto configured = [&](const ServoConfig& c) {
    return servo_configure(servo, c).ok ? ParamStatus::kOk : ParamStatus::kBadValue;
  };
  if (coefficient) {
    *q_coefficient(node.pending_q, at) = value;
    return ParamStatus::kOk;
  }
  ServoConfig c = servo.config;
  if (float* field = config_field(c, p)) {
    *field = value;
    return configured(c);
  }
  switch (p) {
    case Param::kSafeReaction: {
      const float torque_off = static_cast<float>(SafeReactionValue::kTorqueOff);
      const float damped_hold = static_cast<float>(SafeReactionValue::kDampedHold);
      if (value != torque_off && value != damped_hold) return ParamStatus::kBadValue;
      c.supervisor.safe_reaction =
          value == damped_hold ? SafeReaction::kDampedHold : SafeReaction::kTorqueOff;
      return configured(c);
    }
    case Param::kTelemetryRate:
    case Param::kHeartbeatRate:
      if (!(value >= 0.0f && value <= 1000.0f && value <= servo.config.rate_Hz))
        return ParamStatus::kBadValue;
      {
        const bool telemetry = p == Param::kTelemetryRate;
        const float telemetry_Hz = telemetry ? value : node.telemetry_rate_Hz;
        const float heartbeat_Hz = telemetry ? node.heartbeat_rate_Hz : value;
        if (!fits_bus(node, telemetry_Hz, heartbeat_Hz, node.telemetry_format))
          return ParamStatus::kBadValue;  // more than the bus can carry
        (telemetry ? node.telemetry_rate_Hz : node.heartbeat_rate_Hz) = value;
        // The new rate at once: the next frame goes out now (a countdown left from a slow rate
        // would otherwise hold it back for as long as that rate's period).
        (telemetry ? node.ticks_to_telemetry : node.ticks_to_heartbeat) = 0;
      }
      return ParamStatus::kOk;
    case Param::kTelemetryFormat: {
      const float full = static_cast<float>(TelemetryFormat::kFull);
      const float compact = static_cast<float>(TelemetryFormat::kCompact);
      if (value != full && value != compact) return ParamStatus::kBadValue;
      const TelemetryFormat format =
          value == compact ? TelemetryFormat::kCompact : TelemetryFormat::kFull;
      if (!fits_bus(node, node.telemetry_rate_Hz, node.heartbeat_rate_Hz, format))
        return ParamStatus::kBadValue;  // the full format at this rate: more than the bus
      node.telemetry_format = format;
      return ParamStatus::kOk;
    }
    case Param::kQGain: node.pending_q.gain = value; return ParamStatus::kOk;
    case Param::kQCount:
      if (value != std::floor(value) || value < 0.0f || value > static_cast<float>(kMaxBiquads))
        return ParamStatus::kBadValue;
      node.pending_q.count = static_cast<int>(value);
      return ParamStatus::kOk;
    case Param::kQCommit:
      if (value != 1.0f) return ParamStatus::kBadValue;
      return servo_set_q_biquads(servo, node.pending_q) == CommandResult::kOk
                 ? ParamStatus::kOk
                 : ParamStatus::kBadValue;
    default: return ParamStatus::kUnknownIndex;
  }
}

}  // namespace jtf::can
