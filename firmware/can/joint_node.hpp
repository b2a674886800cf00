// The joint's node on the robot bus: decodes commands into servo calls, answers parameter
// requests, rejects bad frames with an ERROR frame and a counter (never touching the setpoint
// or the mode), and sends telemetry and a sequenced heartbeat at their rates.
// Frames for other nodes are normal traffic on a shared bus: they are counted, not answered
// (frames_other_nodes; behind a receive filter on the node's ids they never arrive, see the
// parameter's note in parameters.hpp).
#pragma once
#include <cstdint>

#include "firmware/biquad.hpp"
#include "firmware/can/bus_load.hpp"
#include "firmware/can/parameters.hpp"
#include "firmware/servo.hpp"
#include "hal/can.hpp"

namespace jtf::can {

struct JointNode;
// What a save function answers SAVE_CONFIG with: done (the PARAM_ACK says ok), failed (it says
// save failed), or deferred: the save goes on outside the tick (the board erases flash from its
// idle loop), and joint_node_finish_save() sends the ack when it is over.
enum class SaveOutcome : std::uint8_t { kSaved, kFailed, kDeferred };
// Persists the configuration (board: flash; Linux: a file).
using SaveConfigFn = SaveOutcome (*)(void* context, const Servo& servo, const JointNode& node);

struct JointNode {
  std::uint8_t node_id = 1;
  float telemetry_rate_Hz = 100.0f;  // 0: off
  TelemetryFormat telemetry_format = TelemetryFormat::kFull;
  float bus_bitrate_bps = 1.0e6f;        // the robot bus's, for the rates' bus-load check
  float heartbeat_rate_Hz = 10.0f;       // 0: off
  Mode selected_mode = Mode::kPosition;  // what "enable" starts
  BiquadCascade pending_q;               // Q biquads written over CAN, until q.commit

  std::uint32_t ticks_to_telemetry = 0, ticks_to_heartbeat = 0;
  std::uint16_t heartbeat_sequence = 0;
  std::uint32_t frames_accepted = 0;
  std::uint16_t frames_rejected = 0;  // reported in ERROR frames
  std::uint32_t frames_other_nodes = 0;
  std::uint32_t transmit_failures = 0;

  SaveConfigFn save_config = nullptr;
  void* save_context = nullptr;
};

inline constexpr int kMaxFramesPerTick = 16;  // bound on the work of joint_node_tick

// The worst-case load of the node's periodic frames on the robot bus: telemetry (three 8-byte
// frames, or one in the compact format) and the heartbeat with its BUS_STATUS (two 8-byte
// frames), can::bus_load(); max_rate_Hz is the highest telemetry rate that fits with this
// heartbeat rate.
can::BusLoad robot_bus_load(float telemetry_rate_Hz, float heartbeat_rate_Hz, float bitrate_bps,
                            TelemetryFormat format = TelemetryFormat::kFull);
// The frames of one telemetry set: 3 (full) or 1 (compact).
constexpr int telemetry_frames(TelemetryFormat format) {
  return format == TelemetryFormat::kCompact ? 1 : 3;
}

// Sets the node id (1..63) and copies the servo's Q into the pending cascade.
bool joint_node_init(JointNode& node, std::uint8_t node_id, const Servo& servo);

// One received frame.
void joint_node_handle(JointNode& node, Servo& servo, const hal::CanFrame& frame, hal::CanBus& bus);

// Once per servo tick: at most kMaxFramesPerTick received frames, then telemetry and heartbeat
// when due.
void joint_node_tick(JointNode& node, Servo& servo, hal::CanBus& bus);

// The PARAM_ACK of a deferred SAVE_CONFIG (SaveOutcome::kDeferred), once the save is over.
void joint_node_finish_save(JointNode& node, hal::CanBus& bus, bool saved);

// Parameter access (parameters.hpp); `value` in SI units.
ParamStatus joint_node_read_param(const JointNode& node, const Servo& servo, Param param,
                                  float& value);
ParamStatus joint_node_write_param(JointNode& node, Servo& servo, Param param, float value);

// The heartbeat's and telemetry's flags byte (StatusFlag bits).
std::uint8_t joint_node_flags(const Servo& servo);

}  // namespace jtf::can
