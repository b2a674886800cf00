// The board's flash controller: the template of flash_controller.hpp over the chip's registers
// and its memory-mapped array, compiled once here with the core's flags.
#include "hal/stm32f405/flash_controller.hpp"

namespace jtf::hal::stm32f405 {

template class BasicFlashController<registers::Flash, volatile std::uint32_t*>;

}  // namespace jtf::hal::stm32f405
