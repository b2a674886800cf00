# Torque sensor characterisation: decoupling, static calibration, modal analysis, efficiency.
add_library(jtf_sensor STATIC sensor_analysis.cpp)
target_link_libraries(jtf_sensor PUBLIC jtf_tools_lib jtf_sim jtf_yaml)
target_link_libraries(jtf_sensor PRIVATE jtf_host_flags)

target_sources(jtf PRIVATE cmd_sensor.cpp)
target_link_libraries(jtf PRIVATE jtf_sensor)
