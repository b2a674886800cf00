// The robot-bus node: frame in -> validated -> servo command; telemetry and heartbeat out.
#include "firmware/can/joint_node.hpp"

#include <cmath>

#include "firmware/can/protocol.hpp"
#include "firmware/faults.hpp"
#include "firmware/supervisor.hpp"

namespace jtf::can {
namespace {

hal::CanFrame frame_for(Function f, std::uint8_t node) {
  hal::CanFrame out;
  out.id = can_id(f, node);
  out.dlc = frame_spec(f).length;
  return out;
}

void send(JointNode& node, hal::CanBus& bus, const hal::CanFrame& frame) {
  if (bus.send(frame) != hal::CanStatus::kOk) ++node.transmit_failures;
}

void reject(JointNode& node, hal::CanBus& bus, ErrorReason reason, std::uint8_t function) {
  ++node.frames_rejected;
  hal::CanFrame out = frame_for(Function::kError, node.node_id);
  const FrameSpec& spec = frame_spec(Function::kError);
  encode_field(spec.fields[0], static_cast<float>(reason), out.data);
  encode_field(spec.fields[1], static_cast<float>(function), out.data);
  encode_field(spec.fields[2], static_cast<float>(node.frames_rejected), out.data);
  send(node, bus, out);
}

void ack(JointNode& node, hal::CanBus& bus, Param param, ParamStatus status, float value) {
  hal::CanFrame out = frame_for(Function::kParamAck, node.node_id);
  const FrameSpec& spec = frame_spec(Function::kParamAck);
  encode_field(spec.fields[0], index_of(param), out.data);
  encode_field(spec.fields[1], static_cast<float>(status), out.data);
  encode_field(spec.fields[2], value, out.data);
  send(node, bus, out);
}

// Every field finite and in range, else the reason; `unchecked` (or -1) is a field checked by
// its handler instead.
bool check_fields(const FrameSpec& spec, const std::uint8_t* data, ErrorReason& reason,
                  int unchecked) {
  for (int i = 0; i < spec.field_count; ++i) {
    if (i == unchecked) continue;
    const FieldSpec& field = spec.fields[i];
    const float v = decode_field(field, data);
    if (!std::isfinite(v)) {
      reason = ErrorReason::kNotFinite;
      return false;
    }
    if (field.type != FieldType::kU32 && (v < field.min || v > field.max)) {
      reason = ErrorReason::kOutOfRange;
      return false;
    }
  }
  return true;
}

Param param_of(float index) { return static_cast<Param>(static_cast<std::uint16_t>(index)); }

std::uint8_t flag(StatusFlag f, bool set) { return set ? static_cast<std::uint8_t>(f) : 0u; }

}  // namespace

std::uint8_t joint_node_flags(const Servo& servo) {
  return static_cast<std::uint8_t>(
      flag(StatusFlag::kEnabled, servo.mode != Mode::kDisabled) |
      flag(StatusFlag::kJtfOn, servo.jtf_enabled) |
      flag(StatusFlag::kSensorZeroed, torque_sensor_zeroed(servo.sensor)));
}

bool joint_node_init(JointNode& node, std::uint8_t node_id, const Servo& servo) {
  if (node_id < 1 || node_id > 63) return false;
  node = JointNode{};
  node.node_id = node_id;
  node.pending_q = servo.q_filter;
  return true;
}

void joint_node_handle(JointNode& node, Servo& servo, const hal::CanFrame& frame,
                       hal::CanBus& bus) {
  if (frame.extended || frame.rtr) {  // not part of this protocol
    ++node.frames_other_nodes;
    return;
  }
  const std::uint8_t target = node_of(frame.id), function = function_of(frame.id);
  if (target == 0) {  // broadcast: only "disable all" is honoured
    if (function == static_cast<std::uint8_t>(Function::kSetMode) &&
        frame.dlc == frame_spec(Function::kSetMode).length &&
        frame.data[0] == static_cast<std::uint8_t>(ModeCommand::kDisable))
      servo_set_mode(servo, Mode::kDisabled);
    return;
  }
  if (target != node.node_id) {
    ++node.frames_other_nodes;
    return;
  }
  const FrameSpec* spec = find_frame(function);
  if (spec == nullptr || !spec->to_joint)
    return reject(node, bus, ErrorReason::kUnknownFunction, function);
  if (frame.dlc != spec->length) return reject(node, bus, ErrorReason::kLength, function);
  ErrorReason reason{};
  // PARAM_WRITE's value is checked against the parameter's own range (joint_node_write_param):
  // a NaN or an out-of-range value gets PARAM_ACK status "bad value", so the request is answered.
  const int unchecked = static_cast<Function>(function) == Function::kParamWrite ? 1 : -1;
  if (!check_fields(*spec, frame.data, reason, unchecked))
    return reject(node, bus, reason, function);

  const std::uint8_t* d = frame.data;
  CommandResult result = CommandResult::kOk;
  switch (static_cast<Function>(function)) {
    case Function::kSetMode: {
      const auto command = static_cast<ModeCommand>(d[0]);  // in range: check_fields
      if (command == ModeCommand::kDisable)
        result = servo_set_mode(servo, Mode::kDisabled);
      else if (command == ModeCommand::kEnable)
        result = servo_set_mode(servo, node.selected_mode);
      else {
        node.selected_mode =
            command == ModeCommand::kSelectTorque ? Mode::kTorque : Mode::kPosition;
        if (servo.mode != Mode::kDisabled) result = servo_set_mode(servo, node.selected_mode);
      }
      break;
    }
    case Function::kPositionSetpoint:
      result = servo_set_position(
          servo, {decode_field(spec->fields[0], d), decode_field(spec->fields[1], d),
                  decode_field(spec->fields[2], d)});
      break;
    case Function::kTorqueSetpoint:
      result = servo_set_torque(servo, decode_field(spec->fields[0], d));
      break;
    case Function::kJtf:
      result = servo_set_jtf(servo, d[0] == static_cast<std::uint8_t>(JtfCommand::kOn));
      break;
    case Function::kClearFaults: servo_clear_faults(servo); break;
    case Function::kAutozero: result = servo_start_autozero(servo); break;
    case Function::kParamRead: {
      const Param param = param_of(decode_field(spec->fields[0], d));
      float value = 0.0f;
      const ParamStatus status = joint_node_read_param(node, servo, param, value);
      ack(node, bus, param, status, value);
      break;
    }
    case Function::kParamWrite: {
      const Param param = param_of(decode_field(spec->fields[0], d));
      const ParamStatus status =
          joint_node_write_param(node, servo, param, decode_field(spec->fields[1], d));
      float value = 0.0f;
      joint_node_read_param(node, servo, param, value);
      ack(node, bus, param, status, value);
      break;
    }
    case Function::kSaveConfig: {
      if (raw_u32(d, 0) != kSaveMagic) return reject(node, bus, ErrorReason::kOutOfRange, function);
      const SaveOutcome outcome = node.save_config
                                      ? node.save_config(node.save_context, servo, node)
                                      : SaveOutcome::kFailed;
      if (outcome != SaveOutcome::kDeferred)
        joint_node_finish_save(node, bus, outcome == SaveOutcome::kSaved);
      break;
    }
    default: return reject(node, bus, ErrorReason::kUnknownFunction, function);
  }
  if (result != CommandResult::kOk) return reject(node, bus, ErrorReason::kRefused, function);
  ++node.frames_accepted;
}

namespace {

// BUS_STATUS: the robot bus controller's error counters (hal::CanErrorCounters).
void send_bus_status(JointNode& node, hal::CanBus& bus) {
  const hal::CanErrorCounters c = bus.error_counters();
  const FrameSpec& spec = frame_spec(Function::kBusStatus);
  hal::CanFrame out = frame_for(Function::kBusStatus, node.node_id);
  std::uint8_t flags = 0;
  if (c.known) flags |= static_cast<std::uint8_t>(BusFlag::kCountersKnown);
  if (c.error_warning) flags |= static_cast<std::uint8_t>(BusFlag::kErrorWarning);
  if (c.error_passive) flags |= static_cast<std::uint8_t>(BusFlag::kErrorPassive);
  if (c.bus_off) flags |= static_cast<std::uint8_t>(BusFlag::kBusOff);
  const auto saturated = [](std::uint32_t v) {
    return static_cast<float>(v < 65535u ? v : 65535u);
  };
  encode_field(spec.fields[0], c.tec, out.data);
  encode_field(spec.fields[1], c.rec, out.data);
  encode_field(spec.fields[2], flags, out.data);
  encode_field(spec.fields[3], c.last_error_code, out.data);
  encode_field(spec.fields[4], saturated(c.rx_overruns), out.data);
  encode_field(spec.fields[5], saturated(c.rx_dropped), out.data);
  send(node, bus, out);
}

// The three telemetry frames (telemetry_format full).
void send_telemetry(JointNode& node, const Servo& servo, hal::CanBus& bus) {
  hal::CanFrame motion = frame_for(Function::kTelemetryMotion, node.node_id);
  encode_field(frame_spec(Function::kTelemetryMotion).fields[0], servo.theta_rad, motion.data);
  encode_field(frame_spec(Function::kTelemetryMotion).fields[1], servo.omega_rad_s, motion.data);
  send(node, bus, motion);
  hal::CanFrame torque = frame_for(Function::kTelemetryTorque, node.node_id);
  encode_field(frame_spec(Function::kTelemetryTorque).fields[0], servo.sensor.tau_joint_Nm,
               torque.data);
  encode_field(frame_spec(Function::kTelemetryTorque).fields[1], servo.tau_motor_cmd_Nm,
               torque.data);
  send(node, bus, torque);
  hal::CanFrame state = frame_for(Function::kTelemetryState, node.node_id);
  const FrameSpec& st = frame_spec(Function::kTelemetryState);
  encode_field(st.fields[0], servo.sensor.tau_sensor_V, state.data);
  encode_field(st.fields[1], static_cast<float>(servo.mode), state.data);
  encode_field(st.fields[2], joint_node_flags(servo), state.data);
  encode_field(st.fields[3], servo.faults, state.data);
  send(node, bus, state);
}

// TELEMETRY_COMPACT alone (telemetry_format compact).
void send_compact_telemetry(JointNode& node, const Servo& servo, hal::CanBus& bus) {
  const FrameSpec& spec = frame_spec(Function::kTelemetryCompact);
  hal::CanFrame out = frame_for(Function::kTelemetryCompact, node.node_id);
  encode_field(spec.fields[0], servo.theta_rad, out.data);
  encode_field(spec.fields[1], servo.omega_rad_s, out.data);
  encode_field(spec.fields[2], servo.sensor.tau_sensor_V, out.data);
  send(node, bus, out);
}

}  // namespace

can::BusLoad robot_bus_load(float telemetry_rate_Hz, float heartbeat_rate_Hz, float bitrate_bps,
                            TelemetryFormat format) {
  const int frame_bits = can_frame_worst_bits(8);
  const int set_bits = telemetry_frames(format) * frame_bits;
  const double heartbeat_bits = 2.0 * frame_bits * static_cast<double>(heartbeat_rate_Hz);
  BusLoad l =
      bus_load(set_bits, static_cast<double>(telemetry_rate_Hz), static_cast<double>(bitrate_bps));
  l.load += heartbeat_bits / static_cast<double>(bitrate_bps);
  l.max_rate_Hz = (kMaxBusLoad * static_cast<double>(bitrate_bps) - heartbeat_bits) / set_bits;
  return l;
}

void joint_node_tick(JointNode& node, Servo& servo, hal::CanBus& bus) {
  // A robot bus that went bus-off: the joint can no longer hear its host (kBusOff).
  if (bus.error_counters().bus_off) servo_report_faults(servo, bit(Fault::kBusOff));
  hal::CanFrame frame;
  for (int i = 0; i < kMaxFramesPerTick && bus.receive(frame) == hal::CanStatus::kOk; ++i)
    joint_node_handle(node, servo, frame, bus);

  const auto due = [&](float rate_Hz, std::uint32_t& countdown) {
    if (!(rate_Hz > 0.0f)) return false;
    if (countdown > 0) {
      --countdown;
      return false;
    }
    countdown = static_cast<std::uint32_t>(std::lround(servo.config.rate_Hz / rate_Hz)) - 1u;
    return true;
  };
  if (due(node.telemetry_rate_Hz, node.ticks_to_telemetry)) {
    if (node.telemetry_format == TelemetryFormat::kCompact)
      send_compact_telemetry(node, servo, bus);
    else
      send_telemetry(node, servo, bus);
  }
  if (due(node.heartbeat_rate_Hz, node.ticks_to_heartbeat)) {
    const FrameSpec& hb = frame_spec(Function::kHeartbeat);
    hal::CanFrame out = frame_for(Function::kHeartbeat, node.node_id);
    encode_field(hb.fields[0], static_cast<float>(servo.mode), out.data);
    encode_field(hb.fields[1], joint_node_flags(servo), out.data);
    encode_field(hb.fields[2], bit(fault_code(servo.faults)), out.data);
    encode_field(hb.fields[3], servo.faults, out.data);
    encode_field(hb.fields[4], node.heartbeat_sequence++, out.data);
    send(node, bus, out);
    send_bus_status(node, bus);
  }
}

void joint_node_finish_save(JointNode& node, hal::CanBus& bus, bool saved) {
  ack(node, bus, Param::kSaveConfigAck, saved ? ParamStatus::kOk : ParamStatus::kSaveFailed, 0.0f);
}

}  // namespace jtf::can
