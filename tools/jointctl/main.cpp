// jointctl: the host client of a joint on the robot bus (like moteus_tool / odrivetool).
//   jointctl --can vcan0 --node 1 enable | disable | pos RAD [--vel V --tau T] | torque NM |
//            jtf on|off | clear | get NAME | set NAME VALUE | save | monitor [--seconds S] |
//            decode (a candump log on stdin) | dbc | doc
// Exit codes: 0 ok, 1 the joint refused or did not answer, 2 bad input.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <thread>

#include "firmware/can/parameters.hpp"
#include "firmware/can/protocol.hpp"
#include "hal/linux/socketcan.hpp"
#include "tools/can/can_text.hpp"

namespace {

using namespace jtf;
using namespace jtf::can;
using Clock = std::chrono::steady_clock;

hal::CanFrame command_frame(Function f, int node) {
  hal::CanFrame frame;
  frame.id = can_id(f, static_cast<std::uint8_t>(node));
  frame.dlc = find_frame(static_cast<std::uint8_t>(f))->length;
  return frame;
}

const FieldSpec& field(Function f, int i) { return find_frame(static_cast<std::uint8_t>(f))->fields[i]; }

int param_by_name(const std::string& name) {
  for (const ParamSpec& p : kParams)
    if (name == p.name) return p.index;
  static const char* const kCoefficients[5] = {"b0", "B1", "B2", "A1", "A2"};  // delta form
  for (int s = 0; s < 4; ++s)
    for (int c = 0; c < 5; ++c)
      if (name == "q.section[" + std::to_string(s) + "]." + kCoefficients[c])
        return kQCoefficientBase + 5 * s + c;
  return -1;
}

// Sends `frame` and waits (bounded) for a reply from the node: a PARAM_ACK for `index` or an
// ERROR. Returns 0 ok, 1 refused / no answer.
int send_and_wait(hal::linux_can::SocketCan& bus, const hal::CanFrame& frame, int node,
                  bool want_ack, int index, double timeout_s) {
  if (bus.send(frame) != hal::CanStatus::kOk) {
    std::cerr << "error: send failed\n";
    return 1;
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  hal::CanFrame in;
  while (Clock::now() < deadline) {
    if (bus.receive(in) != hal::CanStatus::kOk) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (node_of(in.id) != node) continue;
    const auto function = static_cast<Function>(function_of(in.id));
    if (function == Function::kError && in.dlc == 4) {
      std::cerr << "refused: " << describe_frame(in) << "\n";
      return 1;
    }
    if (want_ack && function == Function::kParamAck && in.dlc == 7 &&
        static_cast<int>(decode_field(field(Function::kParamAck, 0), in.data)) == index) {
      const int status = static_cast<int>(decode_field(field(Function::kParamAck, 1), in.data));
      const float value = decode_field(field(Function::kParamAck, 2), in.data);
      if (status != 0) {
        std::cerr << "refused: status " << status << " (see docs/can-protocol.md)\n";
        return 1;
      }
      std::cout << value << "\n";
      return 0;
    }
  }
  if (want_ack) {
    std::cerr << "error: no answer from node " << node << " within " << timeout_s << " s\n";
    return 1;
  }
  return 0;  // commands without an answer: silence means accepted
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointctl: command and watch a JTF joint over CAN"};
  std::string interface = "vcan0";
  int node = 1;
  double timeout_s = 0.5;
  app.add_option("--can", interface, "SocketCAN interface");
  app.add_option("--node", node, "joint node id 1..63")->check(CLI::Range(1, 63));
  app.add_option("--timeout", timeout_s, "seconds to wait for an answer");
  app.require_subcommand(1);
  auto* enable = app.add_subcommand("enable", "enable in the selected mode (position by default)");
  auto* disable = app.add_subcommand("disable", "disable (torque off)");
  double value = 0, vel = 0, tau_ff = 0;
  auto* pos = app.add_subcommand("pos", "position setpoint [rad]");
  pos->add_option("theta", value, "rad")->required();
  pos->add_option("--vel", vel, "velocity feedforward, rad/s");
  pos->add_option("--tau", tau_ff, "torque feedforward, N·m");
  auto* torque = app.add_subcommand("torque", "torque setpoint [N·m] (selects torque mode)");
  torque->add_option("tau", value, "N·m")->required();
  std::string on_off, name;
  auto* jtf_cmd = app.add_subcommand("jtf", "joint torque feedback on|off");
  jtf_cmd->add_option("state", on_off)->required()->check(CLI::IsMember({"on", "off"}));
  auto* clear = app.add_subcommand("clear", "clear latched faults");
  auto* get = app.add_subcommand("get", "read a parameter");
  get->add_option("name", name)->required();
  auto* set = app.add_subcommand("set", "write a parameter");
  set->add_option("name", name)->required();
  set->add_option("value", value)->required();
  auto* save = app.add_subcommand("save", "save the configuration");
  double seconds = 0;
  auto* monitor = app.add_subcommand("monitor", "print live telemetry and heartbeats");
  monitor->add_option("--seconds", seconds, "stop after this long (0: until interrupted)");
  auto* decode = app.add_subcommand("decode", "decode a candump log read from stdin");
  auto* dbc = app.add_subcommand("dbc", "print the DBC file for --node");
  auto* doc = app.add_subcommand("doc", "print the frame and parameter tables (Markdown)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (*decode) {
    std::string line;
    hal::CanFrame frame;
    while (std::getline(std::cin, line))
      std::cout << (parse_candump_line(line, frame) ? describe_frame(frame) : "? " + line) << "\n";
    return 0;
  }
  if (*dbc) {
    std::cout << dbc_text(static_cast<std::uint8_t>(node));
    return 0;
  }
  if (*doc) {
    std::cout << markdown_frame_table() << "\n" << markdown_param_table();
    return 0;
  }
  int index = -1;
  if (*get || *set) {
    index = param_by_name(name);
    if (index < 0) {
      std::cerr << "error: unknown parameter '" << name << "' (jointctl doc lists them)\n";
      return 2;
    }
  }
  if ((*pos || *torque || *set) && !std::isfinite(value)) {
    std::cerr << "error: value must be finite\n";
    return 2;
  }

  hal::linux_can::SocketCan bus;
  std::string error;
  const hal::linux_can::CanFilter only_node{static_cast<std::uint32_t>(node), 0x3Fu};
  if (!bus.open(interface, &only_node, 1, error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  hal::CanFrame frame;
  if (*enable || *disable) {
    frame = command_frame(Function::kSetMode, node);
    frame.data[0] = *enable ? 1 : 0;
  } else if (*pos) {
    frame = command_frame(Function::kPositionSetpoint, node);
    encode_field(field(Function::kPositionSetpoint, 0), static_cast<float>(value), frame.data);
    encode_field(field(Function::kPositionSetpoint, 1), static_cast<float>(vel), frame.data);
    encode_field(field(Function::kPositionSetpoint, 2), static_cast<float>(tau_ff), frame.data);
  } else if (*torque) {
    hal::CanFrame mode = command_frame(Function::kSetMode, node);
    mode.data[0] = 2;  // select torque mode
    if (send_and_wait(bus, mode, node, false, 0, 0.05) != 0) return 1;
    frame = command_frame(Function::kTorqueSetpoint, node);
    encode_field(field(Function::kTorqueSetpoint, 0), static_cast<float>(value), frame.data);
  } else if (*jtf_cmd) {
    frame = command_frame(Function::kJtf, node);
    frame.data[0] = on_off == "on" ? 1 : 0;
  } else if (*clear) {
    frame = command_frame(Function::kClearFaults, node);
  } else if (*get) {
    frame = command_frame(Function::kParamRead, node);
    encode_field(field(Function::kParamRead, 0), static_cast<float>(index), frame.data);
    return send_and_wait(bus, frame, node, true, index, timeout_s);
  } else if (*set) {
    frame = command_frame(Function::kParamWrite, node);
    encode_field(field(Function::kParamWrite, 0), static_cast<float>(index), frame.data);
    encode_field(field(Function::kParamWrite, 1), static_cast<float>(value), frame.data);
    return send_and_wait(bus, frame, node, true, index, timeout_s);
  } else if (*save) {
    frame = command_frame(Function::kSaveConfig, node);
    std::memcpy(frame.data, &kSaveMagic, 4);
    return send_and_wait(bus, frame, node, true, 0xFFFF, timeout_s);
  } else if (*monitor) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    hal::CanFrame in;
    while (seconds <= 0 || Clock::now() < end) {
      if (bus.receive(in) == hal::CanStatus::kOk) std::cout << describe_frame(in) << std::endl;
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return 0;
  }
  return send_and_wait(bus, frame, node, false, 0, std::min(timeout_s, 0.05));
}
