// What one servo tick touches: the three devices, bundled so a backend hands them over at once.
// Backends live in sibling folders: hal/sim has all three (the simulated joint and arm);
// hal/stm32f405 has the board's bridge ADC (ADS131M02) and encoder (AS5047P). The core includes
// only the interfaces in this folder.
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
