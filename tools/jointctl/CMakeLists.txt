add_executable(jointctl main.cpp)
target_link_libraries(jointctl PRIVATE jtf_can_client CLI11::CLI11)
target_link_libraries(jointctl PRIVATE jtf_host_flags)
