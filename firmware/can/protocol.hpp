// The joint's CAN protocol on the robot bus: classic CAN 2.0, 11-bit identifiers
// id = (function << 6) | node, node 1..63 (0: broadcast, only for disable). This table is the
// single source of the layout: the encoders/decoders below, docs/can-protocol.md and
// docs/jtf.dbc follow it (tests/test_can_protocol.cpp checks the doc and the DBC against it).
#pragma once
#include <cstdint>

namespace jtf::can {

enum class Function : std::uint8_t {
  // host -> joint
  kSetMode = 0x01,           // enable / disable / select mode
  kPositionSetpoint = 0x02,  // theta_d, velocity and torque feedforward
  kTorqueSetpoint = 0x03,
  kJtf = 0x04,               // JTF on / off
  kClearFaults = 0x05,
  kParamRead = 0x06,
  kParamWrite = 0x07,
  kSaveConfig = 0x08,
  // joint -> host
  kParamAck = 0x10,
  kTelemetryMotion = 0x11,   // theta, omega
  kTelemetryTorque = 0x12,   // tau_J, tau_Md
  kTelemetryState = 0x13,    // tau_S (raw), mode, fault bits
  kHeartbeat = 0x14,
  kError = 0x15,
};

enum class FieldType : std::uint8_t { kU8, kU16, kI16, kU32, kF32 };

struct FieldSpec {
  const char* name;
  std::uint8_t offset;   // byte offset, little endian
  FieldType type;
  float scale;           // physical = raw * scale (1 for floats and plain integers)
  const char* unit;      // SI
  float min, max;        // accepted physical range (host -> joint fields)
};

inline constexpr int kMaxFields = 6;

struct FrameSpec {
  Function function;
  const char* name;
  bool to_joint;         // direction
  std::uint8_t length;   // exact DLC
  int field_count;
  FieldSpec fields[kMaxFields];
  const char* doc;
};

inline constexpr float kBig = 3.0e38f;

// clang-format off
inline constexpr FrameSpec kFrames[] = {
  {Function::kSetMode, "SET_MODE", true, 1, 1,
   {{"command", 0, FieldType::kU8, 1, "", 0, 3}},
   "0 disable, 1 enable (the selected mode), 2 select torque mode, 3 select position mode"},
  {Function::kPositionSetpoint, "POSITION_SETPOINT", true, 8, 3,
   {{"theta_d", 0, FieldType::kF32, 1, "rad", -1.0e4f, 1.0e4f},
    {"omega_ff", 4, FieldType::kI16, 0.001f, "rad/s", -32.768f, 32.767f},
    {"tau_ff", 6, FieldType::kI16, 0.01f, "N·m", -327.68f, 327.67f}},
   "position setpoint with velocity and torque feedforward; feeds the watchdog"},
  {Function::kTorqueSetpoint, "TORQUE_SETPOINT", true, 4, 1,
   {{"tau", 0, FieldType::kF32, 1, "N·m", -1.0e3f, 1.0e3f}},
   "u in torque mode (tau_Md = Q tau_J + u); feeds the watchdog"},
  {Function::kJtf, "JTF", true, 1, 1,
   {{"enabled", 0, FieldType::kU8, 1, "", 0, 1}},
   "joint torque feedback on (1) or off (0)"},
  {Function::kClearFaults, "CLEAR_FAULTS", true, 0, 0, {},
   "clears latched faults; the joint stays disabled"},
  {Function::kParamRead, "PARAM_READ", true, 2, 1,
   {{"index", 0, FieldType::kU16, 1, "", 0, 65535}},
   "read a parameter; answered by PARAM_ACK"},
  {Function::kParamWrite, "PARAM_WRITE", true, 6, 2,
   {{"index", 0, FieldType::kU16, 1, "", 0, 65535},
    {"value", 2, FieldType::kF32, 1, "", -kBig, kBig}},
   "write a parameter; answered by PARAM_ACK"},
  {Function::kSaveConfig, "SAVE_CONFIG", true, 4, 1,
   {{"magic", 0, FieldType::kU32, 1, "", 0, 4.3e9f}},
   "save the configuration; magic must be 0x45564153 (\"SAVE\")"},
  {Function::kParamAck, "PARAM_ACK", false, 7, 3,
   {{"index", 0, FieldType::kU16, 1, "", 0, 65535},
    {"status", 2, FieldType::kU8, 1, "", 0, 255},
    {"value", 3, FieldType::kF32, 1, "", -kBig, kBig}},
   "status 0 ok, 1 unknown index, 2 bad value, 3 read-only, 4 refused now, 5 save failed"},
  {Function::kTelemetryMotion, "TELEMETRY_MOTION", false, 8, 2,
   {{"theta", 0, FieldType::kF32, 1, "rad", -kBig, kBig},
    {"omega", 4, FieldType::kF32, 1, "rad/s", -kBig, kBig}},
   "rotor angle and velocity"},
  {Function::kTelemetryTorque, "TELEMETRY_TORQUE", false, 8, 2,
   {{"tau_joint", 0, FieldType::kF32, 1, "N·m", -kBig, kBig},
    {"tau_motor_cmd", 4, FieldType::kF32, 1, "N·m", -kBig, kBig}},
   "calibrated joint torque tau_J and the motor torque command tau_Md"},
  {Function::kTelemetryState, "TELEMETRY_STATE", false, 8, 4,
   {{"tau_sensor", 0, FieldType::kF32, 1, "V", -kBig, kBig},
    {"mode", 4, FieldType::kU8, 1, "", 0, 255},
    {"flags", 5, FieldType::kU8, 1, "", 0, 255},
    {"fault_bits", 6, FieldType::kU16, 1, "", 0, 65535}},
   "raw sensor output tau_S, mode, flags (bit0 enabled, bit1 JTF on, bit2 zeroed), faults"},
  {Function::kHeartbeat, "HEARTBEAT", false, 8, 5,
   {{"mode", 0, FieldType::kU8, 1, "", 0, 255},
    {"flags", 1, FieldType::kU8, 1, "", 0, 255},
    {"fault_code", 2, FieldType::kU16, 1, "", 0, 65535},
    {"fault_bits", 4, FieldType::kU16, 1, "", 0, 65535},
    {"sequence", 6, FieldType::kU16, 1, "", 0, 65535}},
   "state with a sequence counter that increments by one per heartbeat"},
  {Function::kError, "ERROR", false, 4, 3,
   {{"reason", 0, FieldType::kU8, 1, "", 0, 255},
    {"function", 1, FieldType::kU8, 1, "", 0, 255},
    {"error_count", 2, FieldType::kU16, 1, "", 0, 65535}},
   "a rejected frame: reason 1 length, 2 unknown function, 3 NaN/Inf, 4 out of range, "
   "5 refused by the servo"},
};
// clang-format on

inline constexpr int kFrameCount = static_cast<int>(sizeof(kFrames) / sizeof(kFrames[0]));
inline constexpr std::uint32_t kSaveMagic = 0x45564153u;  // "SAVE" little endian

enum class ErrorReason : std::uint8_t {
  kLength = 1,
  kUnknownFunction = 2,
  kNotFinite = 3,
  kOutOfRange = 4,
  kRefused = 5,
};

constexpr std::uint32_t can_id(Function f, std::uint8_t node) {
  return (static_cast<std::uint32_t>(f) << 6) | (node & 0x3Fu);
}
constexpr std::uint8_t node_of(std::uint32_t id) { return static_cast<std::uint8_t>(id & 0x3Fu); }
constexpr std::uint8_t function_of(std::uint32_t id) {
  return static_cast<std::uint8_t>((id >> 6) & 0x1Fu);
}

// The table entry for a function code, or nullptr.
const FrameSpec* find_frame(std::uint8_t function);

// Field access by the table (little endian). decode_field returns the physical value
// (raw * scale; for kU32 exact only below 2^24 -- compare 32-bit values with raw_u32).
float decode_field(const FieldSpec& field, const std::uint8_t* data);
// Encodes physical / scale, rounded to nearest and saturated to the raw type.
void encode_field(const FieldSpec& field, float physical, std::uint8_t* data);
std::uint32_t raw_u32(const std::uint8_t* data, int offset);

}  // namespace jtf::can
