# Processor-in-the-loop: the scenario (scenario.hpp) with its fixed-size plant, built for the
# board (preset pil: build/pil/bin/jtf-pil.elf, run in QEMU) and for the host (jtf-pil-host).
add_library(jtf_pil_scenario STATIC scenario.cpp plant.cpp)
target_link_libraries(jtf_pil_scenario PUBLIC jtf_can jtf_firmware jtf_hal jtf_common
                      PRIVATE jtf_core_flags)

if(JTF_HOST)
  add_executable(jtf-pil-host host_main.cpp)
  target_link_libraries(jtf-pil-host PRIVATE jtf_pil_scenario jtf_host_flags)
endif()

if(JTF_TARGET STREQUAL "pil")
  jtf_board_image(jtf-pil target_main.cpp LINK jtf_pil_scenario jtf_board_semihosting)
endif()
