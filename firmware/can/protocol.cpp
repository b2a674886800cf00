#include "firmware/can/protocol.hpp"

#include <cmath>
#include <cstring>

namespace jtf::can {
namespace {

template <class T>
T load(const std::uint8_t* p) {
  std::uint8_t bytes[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) bytes[i] = p[i];  // little endian on the wire
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

template <class T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

template <class T>
T saturate(float x, float lo, float hi) {
  const float r = std::nearbyint(x);
  return static_cast<T>(r < lo ? lo : (r > hi ? hi : r));
}

template <class E, int N>
const char* name_in(const ValueName (&names)[N], E value) {
  const char* name =
      value_name(FieldValues{ValueKind::kEnumerated, names, N}, static_cast<std::uint16_t>(value));
  return name ? name : "unknown";
}

}  // namespace

const FrameSpec* find_frame(std::uint8_t function) {
  for (const FrameSpec& f : kFrames)
    if (static_cast<std::uint8_t>(f.function) == function) return &f;
  return nullptr;
}

const FrameSpec& frame_spec(Function f) { return *find_frame(static_cast<std::uint8_t>(f)); }

const char* value_name(const FieldValues& values, std::uint16_t value) {
  if (values.kind != ValueKind::kEnumerated && values.kind != ValueKind::kBits) return nullptr;
  for (int i = 0; i < values.count; ++i)
    if (values.names[i].value == value) return values.names[i].name;
  return nullptr;
}

const char* to_string(Function f) {
  const FrameSpec* spec = find_frame(static_cast<std::uint8_t>(f));
  return spec ? spec->name : "unknown";
}

const char* to_string(FieldType t) {
  switch (t) {
    case FieldType::kU8: return "uint8";
    case FieldType::kU16: return "uint16";
    case FieldType::kI16: return "int16";
    case FieldType::kU32: return "uint32";
    case FieldType::kF32: return "float32";
  }
  return "unknown";
}

const char* to_string(ModeCommand c) { return name_in(kModeCommandNames, c); }
const char* to_string(JtfCommand c) { return name_in(kJtfCommandNames, c); }
const char* to_string(ParamStatus s) { return name_in(kParamStatusNames, s); }
const char* to_string(ErrorReason r) { return name_in(kErrorReasonNames, r); }
const char* to_string(StatusFlag f) { return name_in(kStatusFlagNames, f); }
const char* to_string(BusFlag f) { return name_in(kBusFlagNames, f); }

std::uint32_t raw_u32(const std::uint8_t* data, int offset) {
  return load<std::uint32_t>(data + offset);
}

float decode_field(const FieldSpec& field, const std::uint8_t* data) {
  const std::uint8_t* p = data + field.offset;
  switch (field.type) {
    case FieldType::kU8: return static_cast<float>(p[0]) * field.scale;
    case FieldType::kU16: return static_cast<float>(load<std::uint16_t>(p)) * field.scale;
    case FieldType::kI16: return static_cast<float>(load<std::int16_t>(p)) * field.scale;
    case FieldType::kU32: return static_cast<float>(load<std::uint32_t>(p)) * field.scale;
    case FieldType::kF32: return load<float>(p);
  }
  return 0.0f;
}

void encode_field(const FieldSpec& field, float physical, std::uint8_t* data) {
  std::uint8_t* p = data + field.offset;
  const float raw = field.type == FieldType::kF32 ? physical : physical / field.scale;
  switch (field.type) {
    case FieldType::kU8: p[0] = saturate<std::uint8_t>(raw, 0.0f, 255.0f); break;
    case FieldType::kU16: store(p, saturate<std::uint16_t>(raw, 0.0f, 65535.0f)); break;
    case FieldType::kI16: store(p, saturate<std::int16_t>(raw, -32768.0f, 32767.0f)); break;
    case FieldType::kU32: store(p, saturate<std::uint32_t>(raw, 0.0f, 4294967040.0f)); break;
    case FieldType::kF32: store(p, raw); break;
  }
}

}  // namespace jtf::can
