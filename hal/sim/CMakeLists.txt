# The sim backend: the HAL's devices over the simulated plant (host only, header only).
add_library(jtf_hal_sim INTERFACE)
target_link_libraries(jtf_hal_sim INTERFACE jtf_hal jtf_sim)
# The same devices over the simulated n-joint arm (arm_hal.hpp).
add_library(jtf_hal_sim_arm INTERFACE)
target_link_libraries(jtf_hal_sim_arm INTERFACE jtf_hal jtf_sim_arm jtf_sim)
