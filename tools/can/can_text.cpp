#include "tools/can/can_text.hpp"

#include <cstdio>
#include <sstream>

#include "firmware/can/parameters.hpp"
#include "firmware/can/protocol.hpp"

namespace jtf::can {
namespace {

int bits_of(FieldType t) {
  switch (t) {
    case FieldType::kU8: return 8;
    case FieldType::kU16: case FieldType::kI16: return 16;
    case FieldType::kU32: case FieldType::kF32: return 32;
  }
  return 0;
}

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::kU8: return "uint8";
    case FieldType::kU16: return "uint16";
    case FieldType::kI16: return "int16";
    case FieldType::kU32: return "uint32";
    case FieldType::kF32: return "float32";
  }
  return "?";
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.7g", v);
  return b;
}

// DBC files are read as plain ASCII by most tools: "N·m" becomes "N.m".
std::string ascii(const char* unit) {
  std::string out;
  for (const char* p = unit; *p != '\0'; ++p) {
    if (static_cast<unsigned char>(*p) == 0xC2 && static_cast<unsigned char>(p[1]) == 0xB7) {
      out += '.';
      ++p;
    } else {
      out += *p;
    }
  }
  return out;
}

}  // namespace

std::string dbc_text(std::uint8_t node) {
  std::ostringstream out;
  out << "VERSION \"jtf robot bus, node " << int(node) << "\"\n\nNS_ :\n\nBS_:\n\nBU_: HOST JOINT\n";
  std::ostringstream floats;
  for (const FrameSpec& f : kFrames) {
    const std::uint32_t id = can_id(f.function, node);
    out << "\nBO_ " << id << " " << f.name << ": " << int(f.length) << " "
        << (f.to_joint ? "HOST" : "JOINT") << "\n";
    for (int i = 0; i < f.field_count; ++i) {
      const FieldSpec& s = f.fields[i];
      const bool is_signed = s.type == FieldType::kI16 || s.type == FieldType::kF32;
      out << " SG_ " << s.name << " : " << s.offset * 8 << "|" << bits_of(s.type) << "@1"
          << (is_signed ? "-" : "+") << " (" << g(s.scale) << ",0) [" << g(s.min) << "|"
          << g(s.max) << "] \"" << ascii(s.unit) << "\" " << (f.to_joint ? "JOINT" : "HOST") << "\n";
      if (s.type == FieldType::kF32) floats << "SIG_VALTYPE_ " << id << " " << s.name << " : 1;\n";
    }
  }
  out << "\n" << floats.str();
  return out.str();
}

std::string markdown_frame_table() {
  std::ostringstream out;
  out << "| function | name | direction | DLC | fields (byte offset: name type x scale [unit]) |\n"
      << "| --- | --- | --- | --- | --- |\n";
  for (const FrameSpec& f : kFrames) {
    char code[8];
    std::snprintf(code, sizeof code, "0x%02X", static_cast<unsigned>(f.function));
    out << "| " << code << " | " << f.name << " | " << (f.to_joint ? "host -> joint" : "joint -> host")
        << " | " << int(f.length) << " | ";
    for (int i = 0; i < f.field_count; ++i) {
      const FieldSpec& s = f.fields[i];
      out << (i ? "; " : "") << int(s.offset) << ": " << s.name << " " << type_name(s.type);
      if (s.scale != 1.0f) out << " x " << g(s.scale);
      if (s.unit[0] != '\0') out << " [" << s.unit << "]";
    }
    out << (f.field_count == 0 ? "(none)" : "") << " |\n";
  }
  return out.str();
}

std::string markdown_param_table() {
  std::ostringstream out;
  out << "| index | name | unit | writable |\n| --- | --- | --- | --- |\n";
  for (const ParamSpec& p : kParams)
    out << "| " << p.index << " | " << p.name << " | " << p.unit << " | "
        << (p.writable ? "yes" : "no") << " |\n";
  out << "| 20 + 5 s + c | q.section[s].{b0,B1,B2,A1,A2} delta form (s = 0..3, c = 0..4), "
         "pending until q.commit | | yes |\n";
  return out.str();
}

std::string describe_frame(const hal::CanFrame& frame) {
  std::ostringstream out;
  const FrameSpec* spec = frame.extended ? nullptr : find_frame(function_of(frame.id));
  if (spec == nullptr || frame.dlc != spec->length) {
    char b[16];
    std::snprintf(b, sizeof b, "id 0x%03X [", frame.id);
    out << b;
    for (int i = 0; i < frame.dlc; ++i) {
      std::snprintf(b, sizeof b, "%s%02X", i ? " " : "", frame.data[i]);
      out << b;
    }
    out << "]" << (spec ? " (wrong length for " + std::string(spec->name) + ")" : "");
    return out.str();
  }
  out << "node " << int(node_of(frame.id)) << " " << spec->name;
  for (int i = 0; i < spec->field_count; ++i) {
    const FieldSpec& s = spec->fields[i];
    out << " " << s.name << "=";
    if (s.type == FieldType::kU32) out << raw_u32(frame.data, s.offset);
    else out << g(decode_field(s, frame.data));
    if (s.unit[0] != '\0') out << " " << s.unit;
  }
  return out.str();
}

bool parse_candump_line(const std::string& line, hal::CanFrame& frame) {
  frame = hal::CanFrame{};
  std::istringstream in(line);
  std::string a, b;
  in >> a;
  if (!a.empty() && a[0] == '(') in >> a;  // -L: "(time) iface id#data"
  in >> b;
  std::string id_text, data_text;
  const auto hash = b.find('#');
  if (hash != std::string::npos) {
    id_text = b.substr(0, hash);
    data_text = b.substr(hash + 1);
    if (!data_text.empty() && data_text[0] == 'R') {
      frame.rtr = true;
      data_text.clear();
    }
  } else {  // "iface  123   [4]  DE AD BE EF"
    id_text = b;
    std::string dlc;
    in >> dlc;
    std::string byte;
    while (in >> byte) data_text += byte;
  }
  if (id_text.empty() || data_text.size() % 2 != 0 || data_text.size() > 16) return false;
  try {
    frame.id = static_cast<std::uint32_t>(std::stoul(id_text, nullptr, 16));
    frame.extended = id_text.size() > 3;
    frame.dlc = static_cast<std::uint8_t>(data_text.size() / 2);
    for (std::size_t i = 0; i < frame.dlc; ++i)
      frame.data[i] = static_cast<std::uint8_t>(std::stoul(data_text.substr(2 * i, 2), nullptr, 16));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace jtf::can
