// The sim backend of the HAL: the servo core's devices, wired to a simulated joint (sim/).
// Each device can be overridden for fault-injection tests.
#pragma once
#include <cstdint>
#include <optional>

#include "hal/bridge_adc.hpp"
#include "hal/encoder.hpp"
#include "hal/motor.hpp"
#include "hal/servo_hal.hpp"
#include "sim/plant.hpp"

namespace jtf::hal::sim {

class SimBridgeAdc final : public BridgeAdc {
 public:
  explicit SimBridgeAdc(jtf::sim::Plant& plant) : plant_(plant) {}
  std::int32_t read_counts() override {
    const std::int32_t counts = plant_.sample_adc();
    return forced_counts ? *forced_counts : counts + added_counts;
  }
  std::optional<std::int32_t> forced_counts;  // e.g. a rail: an open bridge
  std::int32_t added_counts = 0;              // e.g. a glitch

 private:
  jtf::sim::Plant& plant_;
};

class SimEncoder final : public Encoder {
 public:
  explicit SimEncoder(jtf::sim::Plant& plant) : plant_(plant) {}
  std::int64_t read_counts() override { return plant_.encoder_counts(); }

 private:
  jtf::sim::Plant& plant_;
};

class SimMotor final : public MotorCommand {
 public:
  explicit SimMotor(jtf::sim::Plant& plant) : plant_(plant) {}
  void command_torque(float tau_motor_cmd_Nm) override {
    last_command_Nm = tau_motor_cmd_Nm;
    plant_.set_motor_command(static_cast<double>(tau_motor_cmd_Nm));
  }
  float last_command_Nm = 0.0f;

 private:
  jtf::sim::Plant& plant_;
};

}  // namespace jtf::hal::sim
