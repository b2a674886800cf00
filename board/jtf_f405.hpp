// The joint controller board, described in one place: a second board is a copy of this file
// with its own pins, clock and rates (and the image built against it). docs/board.md draws the
// pin map and explains the interrupt priorities.
#pragma once
#include <cstdint>

#include "board/startup.hpp"
#include "firmware/cia402/cia402_master.hpp"

namespace jtf::board {

struct Pin {
  unsigned port;  // 0 = GPIOA, 1 = GPIOB, ...
  unsigned pin;   // 0..15
  unsigned af;    // alternate function (RM0090 / datasheet table 9); 0 for a plain output/input
};

// Clock: 8 MHz HSE crystal, PLL to SYSCLK 168 MHz, APB1 42 MHz (timers 84 MHz), APB2 84 MHz
// (hal/stm32f405/clock.hpp, kPll168MHz).
inline constexpr std::uint32_t kHseHz = 8'000'000;

// The servo tick: TIM2 update at the servo rate (hal/stm32f405/tick_timer.hpp).
inline constexpr std::uint32_t kServoRateHz = 10'000;
inline constexpr std::uint32_t kWatchdogTimeoutUs = 5'000;  // IWDG: 50 missed ticks
// During a SAVE_CONFIG: far above one 16 KB sector's erase (hundreds of milliseconds,
// flash_controller.hpp; the store erases at most one per save) and the record's programming,
// even with the fastest LSI (47 kHz: 2.7 s).
inline constexpr std::uint32_t kSaveWatchdogTimeoutUs = 4'000'000;

// CAN1 = the robot bus (the joint's node, firmware/can), CAN2 = the drive bus (the CiA 402
// master of the motor drive, firmware/cia402). Both 1 Mbit/s.
inline constexpr Pin kCan1Rx{1, 8, 9}, kCan1Tx{1, 9, 9};    // PB8, PB9 AF9
inline constexpr Pin kCan2Rx{1, 12, 9}, kCan2Tx{1, 13, 9};  // PB12, PB13 AF9
inline constexpr std::uint32_t kRobotBusBps = 1'000'000;
inline constexpr std::uint32_t kDriveBusBps = 1'000'000;
inline constexpr std::uint8_t kNodeId = 1;       // on the robot bus (jointctl --node 1)
inline constexpr std::uint8_t kDriveNodeId = 1;  // the drive's CANopen node-ID
// The drive cycle (SYNC + PDOs, the drive holding its torque in between): 2 kHz, every 5th tick;
// its 380 worst-case bits take 76 % of the 1 Mbit/s drive bus (the limit is 80 %).
inline constexpr std::uint32_t kDriveRateHz = 2'000;

// The bridge ADC (ADS131M02 class) on SPI1, data-ready on PC4 (EXTI4, falling edge).
inline constexpr Pin kAdcSck{0, 5, 5}, kAdcMiso{0, 6, 5}, kAdcMosi{0, 7, 5};  // PA5-7 AF5
inline constexpr Pin kAdcCs{0, 4, 0};                                         // PA4 output
inline constexpr Pin kAdcDataReady{2, 4, 0};                                  // PC4 input
inline constexpr std::uint32_t kAdcSpiBr = 2;  // 84 MHz / 8 = 10.5 MHz (device: 25 MHz max)

// The rotor encoder (AS5047P class) on SPI3.
inline constexpr Pin kEncSck{2, 10, 6}, kEncMiso{2, 11, 6}, kEncMosi{2, 12, 6};  // PC10-12 AF6
inline constexpr Pin kEncCs{0, 15, 0};                                           // PA15 output
inline constexpr std::uint32_t kEncSpiBr = 2;  // 42 MHz / 8 = 5.25 MHz (device: 10 MHz max)

// Interrupt priorities, 0 the most urgent (4 bits on the STM32F4). The sensor transfers sit
// above the tick so that the tick never waits on SPI; the CAN receive rings below it.
inline constexpr std::uint8_t kPrioritySensors = 1;  // EXTI4 + SPI1 (equal: one frame), SPI3
inline constexpr std::uint8_t kPriorityTick = 2;     // TIM2: the servo tick
inline constexpr std::uint8_t kPriorityCan = 3;      // CAN1/CAN2 RX0/RX1
// Everything else (the idle loop) runs below these.

static_assert(kServoRateHz % kDriveRateHz == 0, "the drive cycle divides the servo rate");
static_assert(cia402::drive_cycle_bus_load(kDriveRateHz, kDriveBusBps).load <= can::kMaxBusLoad,
              "the drive cycle must fit 80 % of the drive bus");

}  // namespace jtf::board
