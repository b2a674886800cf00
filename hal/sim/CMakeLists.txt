# The sim backend: the HAL wired to the simulated joint (host only).
add_library(jtf_hal_sim STATIC sim_joint.cpp)
target_link_libraries(jtf_hal_sim PUBLIC jtf_firmware jtf_rig jtf_sim)
target_compile_options(jtf_hal_sim PRIVATE -Wall -Wextra -Werror)
