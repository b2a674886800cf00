#include "firmware/can/saved_params.hpp"

#include <cstring>

namespace jtf::can {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
void put_f32(std::uint8_t* p, float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}
float get_f32(const std::uint8_t* p) {
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) bits |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  float v = 0.0f;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// What the record holds of a table parameter: writable, and not the commit (an action).
bool saved(const ParamSpec& spec) { return spec.writable && spec.param != Param::kQCommit; }

}  // namespace

std::size_t saved_params_encode(const JointNode& node, const Servo& servo,
                                std::span<std::uint8_t> out) {
  if (out.size() < kSavedParamsMaxBytes) return 0;
  // The Q in force, not whatever is pending: the node answers reads of the Q from its pending
  // cascade, so the record is made on a node whose pending Q is the servo's.
  JointNode in_force = node;
  in_force.pending_q = servo.q_filter;
  std::size_t n = 0;
  std::uint8_t* entry = out.data() + kSavedParamsHeaderBytes;
  const auto add = [&](Param p) {
    float value = 0.0f;
    (void)joint_node_read_param(in_force, servo, p, value);  // a table parameter: always kOk
    put_u16(entry, index_of(p));
    put_f32(entry + 2, value);
    entry += kSavedParamsEntryBytes;
    ++n;
  };
  for (const ParamSpec& spec : kParams)
    if (saved(spec)) add(spec.param);
  for (int s = 0; s < kMaxBiquads; ++s)
    for (int c = 0; c < kQCoefficientsPerSection; ++c)
      add(q_coefficient_param(s, static_cast<QCoefficient>(c)));
  put_u16(out.data(), kSavedParamsFormat);
  put_u16(out.data() + 2, static_cast<std::uint16_t>(n));
  return kSavedParamsHeaderBytes + n * kSavedParamsEntryBytes;
}

SavedParamsResult saved_params_apply(JointNode& node, Servo& servo,
                                     std::span<const std::uint8_t> record) {
  SavedParamsResult result;
  if (record.size() < kSavedParamsHeaderBytes) return {SavedParamsStatus::kTooShort};
  if (get_u16(record.data()) != kSavedParamsFormat) return {SavedParamsStatus::kWrongFormat};
  const std::size_t count = get_u16(record.data() + 2);
  if (count > kSavedParamsMaxEntries) return {SavedParamsStatus::kTooMany};
  if (record.size() < kSavedParamsHeaderBytes + count * kSavedParamsEntryBytes)
    return {SavedParamsStatus::kTooShort};
  Servo trial_servo = servo;
  JointNode trial_node = node;
  // The rates are checked together against the bus (robot_bus_load): both off first and the
  // lighter telemetry format, so that the saved rates and format are judged together whatever
  // order the entries come in (each write checks the load of what is set so far).
  trial_node.telemetry_rate_Hz = 0.0f;
  trial_node.heartbeat_rate_Hz = 0.0f;
  trial_node.telemetry_format = TelemetryFormat::kCompact;
  bool format_in_record = false;
  const std::uint8_t* entry = record.data() + kSavedParamsHeaderBytes;
  for (std::size_t i = 0; i < count; ++i, entry += kSavedParamsEntryBytes) {
    const Param p = static_cast<Param>(get_u16(entry));
    const ParamStatus status =
        p == Param::kQCommit
            ? ParamStatus::kReadOnly  // an action, never in a record
            : joint_node_write_param(trial_node, trial_servo, p, get_f32(entry + 2));
    if (status != ParamStatus::kOk) return {SavedParamsStatus::kRefused, i, p, status};
    format_in_record = format_in_record || p == Param::kTelemetryFormat;
  }
  // A record without the format (saved before it existed) keeps the node's: written last, so
  // that it is judged against the record's rates.
  if (!format_in_record) {
    const ParamStatus status =
        joint_node_write_param(trial_node, trial_servo, Param::kTelemetryFormat,
                               static_cast<float>(node.telemetry_format));
    if (status != ParamStatus::kOk)
      return {SavedParamsStatus::kRefused, count, Param::kTelemetryFormat, status};
  }
  if (joint_node_write_param(trial_node, trial_servo, Param::kQCommit, 1.0f) != ParamStatus::kOk)
    return {SavedParamsStatus::kQRefused};
  servo = trial_servo;
  node = trial_node;
  return result;
}

const char* to_string(SavedParamsStatus status) {
  switch (status) {
    case SavedParamsStatus::kOk: return "ok";
    case SavedParamsStatus::kTooShort: return "record too short";
    case SavedParamsStatus::kWrongFormat: return "unknown record format";
    case SavedParamsStatus::kTooMany: return "more entries than a record holds";
    case SavedParamsStatus::kRefused: return "an entry refused by the parameter's checks";
    case SavedParamsStatus::kQRefused: return "the saved Q failed the commit's checks";
  }
  return "unknown";
}

}  // namespace jtf::can
