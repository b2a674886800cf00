# The simulated joint (host only).
add_library(jtf_sim STATIC
  bridge.cpp
  disturbance.cpp
  plant.cpp
  plant_config.cpp
  sensor_rigs.cpp
  state_space.cpp)
target_include_directories(jtf_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jtf_sim PUBLIC Eigen3::Eigen)
target_compile_options(jtf_sim PRIVATE -Wall -Wextra -Werror)

# YAML configuration of a whole rig (plant + servo).
add_library(jtf_rig STATIC rig_config.cpp)
target_link_libraries(jtf_rig PUBLIC jtf_sim jtf_firmware yaml-cpp)
target_compile_options(jtf_rig PRIVATE -Wall -Wextra -Werror)

# The chapter's experiments on the simulated joint running the servo core.
add_library(jtf_experiments STATIC experiments.cpp)
target_link_libraries(jtf_experiments PUBLIC jtf_hal_sim)
target_compile_options(jtf_experiments PRIVATE -Wall -Wextra -Werror)
