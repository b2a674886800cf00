// The drive follows the servo: the CiA 402 master's request from the servo's state, set in the
// tick before the master's own, so that the drive cycle of that tick already carries it.
//   servo enabled, no fault             operation enabled (0x06 -> 0x07 -> 0x0F): torque passes
//   servo disabled                      switched on (disable operation 0x07, T5): power stage
//                                       ready, no torque; enabling is one transition (T4)
//   faulted, safe reaction torque off   switched on, as disabled
//   faulted, safe reaction damped hold  operation enabled: the hold brakes through the drive
// Header only: no state, bounded (two calls).
#pragma once
#include "firmware/cia402/cia402_master.hpp"
#include "firmware/servo.hpp"

namespace jtf::cia402 {

// True while the servo commands a torque of its own (servo_tick.cpp, step 6).
inline bool servo_commands_torque(const Servo& servo) {
  if (servo.faults != 0) return servo.config.supervisor.safe_reaction == SafeReaction::kDampedHold;
  return servo.mode != Mode::kDisabled;
}

// The master's tick in the servo tick, after servo_tick().
inline void drive_master_tick(Cia402Master& master, const Servo& servo) {
  master.request(servo_commands_torque(servo) ? DriveRequest::kOperationEnabled
                                              : DriveRequest::kSwitchedOn);
  master.tick();
}

}  // namespace jtf::cia402
