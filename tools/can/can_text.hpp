// Text forms of the robot-bus protocol, all generated from firmware/can/protocol.hpp's table:
// the DBC file (docs/jtf.dbc), the Markdown frame table of docs/can-protocol.md, and
// human-readable decoding of frames (jointctl decode / monitor).
#pragma once
#include <cstdint>
#include <string>

#include "hal/can.hpp"

namespace jtf::can {

std::string dbc_text(std::uint8_t node);
std::string markdown_frame_table();
std::string markdown_param_table();

// "node 1 TELEMETRY_MOTION theta=0.1 rad omega=0 rad/s"; unknown frames as "id 0x123 [..]".
std::string describe_frame(const hal::CanFrame& frame);

// Parses candump's formats: "(1.0) vcan0 123#DEADBEEF" (-L) and "  vcan0  123   [4]  DE AD BE EF".
bool parse_candump_line(const std::string& line, hal::CanFrame& frame);

}  // namespace jtf::can
