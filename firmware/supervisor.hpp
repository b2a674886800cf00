// The supervisor's door for faults detected outside the servo tick: by a backend's drivers (the
// board's encoder integrity checks, the bridge ADC's data-ready) or by what runs the tick (an
// overrun of the board's tick timer or of a loop runner). A reported fault latches like the
// tick's own (faults.hpp) and disables the servo at once, so the tick that follows commands the
// safe reaction; servo_clear_faults() clears it, and the runner reports it again while the cause
// is still there.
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
