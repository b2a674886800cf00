add_executable(jointctl main.cpp)
target_link_libraries(jointctl PRIVATE jtf_can_tools jtf_hal_linux CLI11::CLI11)
target_link_libraries(jointctl PRIVATE jtf_host_flags)
