// The supervisor's latch: the tick latches its own faults through it, and so does whatever detects
// a fault outside the tick (an overrun of the board's tick timer or of a loop runner, the node's
// bus-off). A fault latches (faults.hpp) and disables the servo at once, so the tick commands the
// safe reaction from then on; servo_clear_faults() clears it, and the runner reports it again while
// the cause is still there.
#pragma once
#include "firmware/faults.hpp"
#include "firmware/servo.hpp"

namespace jtf {

inline void servo_report_faults(Servo& servo, FaultBits faults) {
  if (faults == 0) return;
  servo.faults |= faults;
  servo.mode = Mode::kDisabled;
}

}  // namespace jtf
