# The portable servo core. Built for the host here and for the board by toolchain/.
add_library(jtf_firmware STATIC
  biquad.cpp
  polynomial_roots.cpp
  config_check.cpp
  pid.cpp
  servo_commands.cpp
  servo_tick.cpp
  torque_sensor.cpp)
target_include_directories(jtf_firmware PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jtf_firmware PUBLIC jtf_hal PRIVATE jtf_core_flags)
# On the host the core is the closed-loop simulation's hot path (the servo tick in every
# simulated joint): -O3 there, except in a Debug build. The same IEEE operations in the same
# order, so the same bits as the board's -O2 (toolchain/arm-none-eabi.cmake): the
# processor-in-the-loop hash checks it.
if(NOT CMAKE_CROSSCOMPILING)
  target_compile_options(jtf_firmware PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
endif()
