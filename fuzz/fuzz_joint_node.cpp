// libFuzzer target: the robot-bus node's decoders (firmware/can). The input is a sequence of
// frames (2 bytes id, 1 byte dlc, 8 bytes data each) sent to an enabled joint; between frames
// the servo ticks. Invariants: no crash, no sanitizer report, and the setpoint stays finite and
// in range, the mode valid, whatever arrives.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/can/joint_node.hpp"
#include "hal/loopback/loopback_bus.hpp"

namespace {

struct Adc final : jtf::hal::BridgeAdc {
  std::int32_t read_counts() override { return 100; }
};
struct Encoder final : jtf::hal::Encoder {
  std::int64_t read_counts() override { return 0; }
};
struct Motor final : jtf::hal::MotorCommand {
  void command_torque(float) override {}
};

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Adc adc;
  static Encoder encoder;
  static Motor motor;
  static jtf::hal::ServoHal hal{adc, encoder, motor};
  static jtf::hal::loopback::LoopbackBus bus;
  static jtf::hal::loopback::Endpoint* port = bus.attach();
  static jtf::hal::loopback::Endpoint* host = bus.attach();
  static jtf::Servo servo;
  jtf::ServoConfig config;
  config.sensor.autozero_samples = 0;
  if (!jtf::servo_init(servo, config).ok) std::abort();
  jtf::can::JointNode node;
  jtf::can::joint_node_init(node, 1, servo);
  jtf::servo_set_mode(servo, jtf::Mode::kPosition);
  for (std::size_t at = 0; at + 11 <= size; at += 11) {
    jtf::hal::CanFrame frame;
    frame.id = static_cast<std::uint32_t>(data[at] | (data[at + 1] << 8)) & 0x7FFu;
    frame.dlc = static_cast<std::uint8_t>(data[at + 2] % 9);
    std::memcpy(frame.data, data + at + 3, 8);
    jtf::can::joint_node_handle(node, servo, frame, *port);
    jtf::servo_tick(servo, hal);
    jtf::hal::CanFrame answer;
    while (host->receive(answer) == jtf::hal::CanStatus::kOk) {
    }
    check(std::isfinite(servo.position_setpoint.theta_rad) &&
          std::fabs(servo.position_setpoint.theta_rad) <= jtf::kMaxSetpointAngleRad);
    check(std::isfinite(servo.torque_setpoint_Nm));
    check(static_cast<int>(servo.mode) <= 2);
    check(std::isfinite(servo.tau_motor_cmd_Nm));
  }
  return 0;
}
