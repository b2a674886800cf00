#include "hal/stm32f405/iwdg.hpp"

namespace jtf::hal::stm32f405 {

using namespace registers;

IwdgStatus IndependentWatchdog::start(std::uint32_t timeout_us, std::uint32_t lsi_Hz,
                                      std::uint32_t polls) {
  const IwdgSetting setting = iwdg_setting(timeout_us, lsi_Hz);
  if (!setting.ok) return IwdgStatus::kNotRepresentable;
  iwdg_.KR = kIwdgKeyStart;  // the LSI starts; PR/RLR updates need it running
  iwdg_.KR = kIwdgKeyUnlock;
  iwdg_.PR = setting.pr;
  iwdg_.RLR = setting.rlr;
  bool updated = false;
  for (std::uint32_t i = 0; i < polls && !updated; ++i)
    updated = (iwdg_.SR & (kIwdgSrPvu | kIwdgSrRvu)) == 0;
  refresh();  // the counter restarts from the new reload
  return updated ? IwdgStatus::kRunning : IwdgStatus::kUpdateTimeout;
}

}  // namespace jtf::hal::stm32f405
