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

// What the master has followed of the servo: the CLEAR_FAULTS it has seen.
struct DriveFollower {
  std::uint16_t clear_requests_seen = 0;
};

// Before servo_tick(): a CLEAR_FAULTS since the last tick clears the master's faults too
// (fault_reset(): the drive's fault reset for a drive fault, reported as no fault while it is
// pending; a new bring-up for any other), so that the servo's tick that follows does not latch
// the drive's old fault again, and a joint whose cause is gone comes back without a restart. A
// drive fault whose reset does not take is reported again, and latched again.
inline void drive_follow_clears(Cia402Master& master, const Servo& servo, DriveFollower& follower) {
  if (servo.clear_requests == follower.clear_requests_seen) return;
  follower.clear_requests_seen = servo.clear_requests;
  if (master.faults() != 0 || master.phase() == MasterPhase::kFault) master.fault_reset();
}

// The master's tick in the servo tick, after servo_tick().
inline void drive_master_tick(Cia402Master& master, const Servo& servo) {
  master.request(servo_commands_torque(servo) ? DriveRequest::kOperationEnabled
                                              : DriveRequest::kSwitchedOn);
  master.tick();
}

}  // namespace jtf::cia402
