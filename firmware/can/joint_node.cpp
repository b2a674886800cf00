// The robot-bus node: frame in -> validated -> servo command; telemetry and heartbeat out.
#include "firmware/can/joint_node.hpp"

#include <cmath>

#include "firmware/can/protocol.hpp"
#include "firmware/faults.hpp"

namespace jtf::can {
namespace {

hal::CanFrame frame_for(Function f, std::uint8_t node) {
  hal::CanFrame out;
  out.id = can_id(f, node);
  const FrameSpec* spec = find_frame(static_cast<std::uint8_t>(f));
  out.dlc = spec ? spec->length : 0;
  return out;
}

void send(JointNode& node, hal::CanBus& bus, const hal::CanFrame& frame) {
  if (bus.send(frame) != hal::CanStatus::kOk) ++node.transmit_failures;
}

void reject(JointNode& node, hal::CanBus& bus, ErrorReason reason, std::uint8_t function) {
  ++node.frames_rejected;
  hal::CanFrame out = frame_for(Function::kError, node.node_id);
  const FrameSpec& spec = *find_frame(static_cast<std::uint8_t>(Function::kError));
  encode_field(spec.fields[0], static_cast<float>(reason), out.data);
  encode_field(spec.fields[1], static_cast<float>(function), out.data);
  encode_field(spec.fields[2], static_cast<float>(node.frames_rejected), out.data);
  send(node, bus, out);
}

void ack(JointNode& node, hal::CanBus& bus, std::uint16_t index, std::uint8_t status,
         float value) {
  hal::CanFrame out = frame_for(Function::kParamAck, node.node_id);
  const FrameSpec& spec = *find_frame(static_cast<std::uint8_t>(Function::kParamAck));
  encode_field(spec.fields[0], index, out.data);
  encode_field(spec.fields[1], status, out.data);
  encode_field(spec.fields[2], value, out.data);
  send(node, bus, out);
}

// Every field finite and in range, else the reason.
bool check_fields(const FrameSpec& spec, const std::uint8_t* data, ErrorReason& reason) {
  for (int i = 0; i < spec.field_count; ++i) {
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

std::uint16_t u16(float v) { return static_cast<std::uint16_t>(v); }

}  // namespace

std::uint8_t joint_node_flags(const Servo& servo) {
  return static_cast<std::uint8_t>((servo.mode != Mode::kDisabled ? 1u : 0u) |
                                   (servo.jtf_enabled ? 2u : 0u) |
                                   (torque_sensor_zeroed(servo.sensor) ? 4u : 0u));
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
    if (function == static_cast<std::uint8_t>(Function::kSetMode) && frame.dlc == 1 &&
        frame.data[0] == 0)
      servo_set_mode(servo, Mode::kDisabled);
    return;
  }
  if (target != node.node_id) {
    ++node.frames_other_nodes;
    return;
  }
  const FrameSpec* spec = find_frame(function);
  if (spec == nullptr || !spec->to_joint) return reject(node, bus, ErrorReason::kUnknownFunction, function);
  if (frame.dlc != spec->length) return reject(node, bus, ErrorReason::kLength, function);
  ErrorReason reason{};
  if (!check_fields(*spec, frame.data, reason)) return reject(node, bus, reason, function);

  const std::uint8_t* d = frame.data;
  CommandResult result = CommandResult::kOk;
  switch (static_cast<Function>(function)) {
    case Function::kSetMode: {
      const std::uint8_t command = d[0];
      if (command == 0) result = servo_set_mode(servo, Mode::kDisabled);
      else if (command == 1) result = servo_set_mode(servo, node.selected_mode);
      else {
        node.selected_mode = command == 2 ? Mode::kTorque : Mode::kPosition;
        if (servo.mode != Mode::kDisabled) result = servo_set_mode(servo, node.selected_mode);
      }
      break;
    }
    case Function::kPositionSetpoint:
      result = servo_set_position(servo, {decode_field(spec->fields[0], d),
                                          decode_field(spec->fields[1], d),
                                          decode_field(spec->fields[2], d)});
      break;
    case Function::kTorqueSetpoint:
      result = servo_set_torque(servo, decode_field(spec->fields[0], d));
      break;
    case Function::kJtf:
      result = servo_set_jtf(servo, d[0] == 1);
      break;
    case Function::kClearFaults:
      servo_clear_faults(servo);
      break;
    case Function::kParamRead: {
      const std::uint16_t index = u16(decode_field(spec->fields[0], d));
      float value = 0.0f;
      const std::uint8_t status = joint_node_read_param(node, servo, index, value);
      ack(node, bus, index, status, value);
      break;
    }
    case Function::kParamWrite: {
      const std::uint16_t index = u16(decode_field(spec->fields[0], d));
      const std::uint8_t status =
          joint_node_write_param(node, servo, index, decode_field(spec->fields[1], d));
      float value = 0.0f;
      joint_node_read_param(node, servo, index, value);
      ack(node, bus, index, status, value);
      break;
    }
    case Function::kSaveConfig: {
      if (raw_u32(d, 0) != kSaveMagic) return reject(node, bus, ErrorReason::kOutOfRange, function);
      const bool saved = node.save_config && node.save_config(node.save_context, servo, node);
      ack(node, bus, 0xFFFF, saved ? 0 : 5, 0.0f);
      break;
    }
    default:
      return reject(node, bus, ErrorReason::kUnknownFunction, function);
  }
  if (result != CommandResult::kOk) return reject(node, bus, ErrorReason::kRefused, function);
  ++node.frames_accepted;
}

void joint_node_tick(JointNode& node, Servo& servo, hal::CanBus& bus) {
  hal::CanFrame frame;
  for (int i = 0; i < kMaxFramesPerTick && bus.receive(frame) == hal::CanStatus::kOk; ++i)
    joint_node_handle(node, servo, frame, bus);

  const auto due = [&](float rate_Hz, std::uint32_t& countdown) {
    if (!(rate_Hz > 0.0f)) return false;
    if (countdown > 0) {
      --countdown;
      return false;
    }
    countdown = static_cast<std::uint32_t>(servo.config.rate_Hz / rate_Hz + 0.5f) - 1u;
    return true;
  };
  if (due(node.telemetry_rate_Hz, node.ticks_to_telemetry)) {
    const auto spec = [](Function f) { return *find_frame(static_cast<std::uint8_t>(f)); };
    hal::CanFrame motion = frame_for(Function::kTelemetryMotion, node.node_id);
    encode_field(spec(Function::kTelemetryMotion).fields[0], servo.theta_rad, motion.data);
    encode_field(spec(Function::kTelemetryMotion).fields[1], servo.omega_rad_s, motion.data);
    send(node, bus, motion);
    hal::CanFrame torque = frame_for(Function::kTelemetryTorque, node.node_id);
    encode_field(spec(Function::kTelemetryTorque).fields[0], servo.sensor.tau_joint_Nm, torque.data);
    encode_field(spec(Function::kTelemetryTorque).fields[1], servo.tau_motor_cmd_Nm, torque.data);
    send(node, bus, torque);
    hal::CanFrame state = frame_for(Function::kTelemetryState, node.node_id);
    const FrameSpec st = spec(Function::kTelemetryState);
    encode_field(st.fields[0], servo.sensor.tau_sensor_V, state.data);
    encode_field(st.fields[1], static_cast<float>(servo.mode), state.data);
    encode_field(st.fields[2], joint_node_flags(servo), state.data);
    encode_field(st.fields[3], servo.faults, state.data);
    send(node, bus, state);
  }
  if (due(node.heartbeat_rate_Hz, node.ticks_to_heartbeat)) {
    const FrameSpec& hb = *find_frame(static_cast<std::uint8_t>(Function::kHeartbeat));
    hal::CanFrame out = frame_for(Function::kHeartbeat, node.node_id);
    encode_field(hb.fields[0], static_cast<float>(servo.mode), out.data);
    encode_field(hb.fields[1], joint_node_flags(servo), out.data);
    encode_field(hb.fields[2], fault_code(servo.faults), out.data);
    encode_field(hb.fields[3], servo.faults, out.data);
    encode_field(hb.fields[4], node.heartbeat_sequence++, out.data);
    send(node, bus, out);
  }
}

}  // namespace jtf::can
