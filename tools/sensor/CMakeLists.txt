# Torque sensor characterisation: decoupling, static calibration, modal analysis, efficiency.
add_library(jtf_sensor STATIC sensor_analysis.cpp)
target_link_libraries(jtf_sensor PUBLIC jtf_tools_lib jtf_sim yaml-cpp)
target_compile_options(jtf_sensor PRIVATE -Wall -Wextra -Werror)

target_sources(jtf PRIVATE cmd_sensor.cpp)
target_link_libraries(jtf PRIVATE jtf_sensor)
