// What one servo tick touches: the three devices, bundled so a backend hands them over at once.
// Backends live in sibling folders (hal/sim today; hal/linux and the board later) and the core
// includes only the interfaces in this folder.
#pragma once
#include "hal/bridge_adc.hpp"
#include "hal/encoder.hpp"
#include "hal/motor.hpp"

namespace jtf::hal {

struct ServoHal {
  BridgeAdc& bridge_adc;
  Encoder& encoder;
  MotorCommand& motor;
};

}  // namespace jtf::hal
