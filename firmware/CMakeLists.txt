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
