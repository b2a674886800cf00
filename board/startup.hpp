// What board/startup.cpp (the vector table and the reset handler) expects from an image, and the
// interrupt handlers it routes. Each handler is a weak alias of the default handler, so an image
// defines only the ones it uses (extern "C", these names); every other exception or interrupt
// calls unexpected_interrupt().
#pragma once

namespace jtf::board {

// STM32F405 interrupt numbers (RM0090 table 61) of the handlers below.
inline constexpr int kIrqExti4 = 10;   // the bridge ADC's data-ready line
inline constexpr int kIrqCan1Tx = 19;  // robot bus
inline constexpr int kIrqCan1Rx0 = 20;
inline constexpr int kIrqCan1Rx1 = 21;
inline constexpr int kIrqCan1Sce = 22;  // status change / error (bus-off)
inline constexpr int kIrqTim2 = 28;     // the servo tick
inline constexpr int kIrqSpi1 = 35;     // the bridge ADC
inline constexpr int kIrqSpi3 = 51;     // the rotor encoder
inline constexpr int kIrqCan2Tx = 63;   // drive bus
inline constexpr int kIrqCan2Rx0 = 64;
inline constexpr int kIrqCan2Rx1 = 65;
inline constexpr int kIrqCan2Sce = 66;

// Defined by the image: its main program (the reset handler calls it once start-up is done; C++
// forbids calling main() itself).
int image_main();
// Defined by the image: an exception or interrupt it has no handler for (a fault). Never returns.
[[noreturn]] void unexpected_interrupt();
// Defined by the image: image_main() returned `code` (board: reset; PIL: exit QEMU). Never returns.
[[noreturn]] void halt(int code);

}  // namespace jtf::board

extern "C" {
void systick_handler();
void exti4_handler();
void can1_tx_handler();
void can1_rx0_handler();
void can1_rx1_handler();
void can1_sce_handler();
void tim2_handler();
void spi1_handler();
void spi3_handler();
void can2_tx_handler();
void can2_rx0_handler();
void can2_rx1_handler();
void can2_sce_handler();
}
