// The motor torque command: the input tau_Md of the actuator H(s) (eq. 26).
#pragma once

namespace jtf::hal {

class MotorCommand {
 public:
  // Desired motor torque in N·m, already limited by the servo core. Never blocks.
  virtual void command_torque(float tau_motor_cmd_Nm) = 0;

 protected:
  ~MotorCommand() = default;
};

}  // namespace jtf::hal
