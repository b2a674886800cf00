# What closes a loop (host only): the servo core + a HAL backend + the simulated plant.
#   jtf_closed_loop         the YAML rig (plant + servo), SimJoint, the chapter's experiments
#   jtf_closed_loop_cia402  the simulated CiA 402 drive on a CAN bus, acting on the plant
#   jtf_closed_loop_linux   jointd's wiring: the sim HAL or the CiA 402 master over SocketCAN
add_library(jtf_closed_loop STATIC rig_config.cpp saved_config.cpp sim_joint.cpp experiments.cpp)
target_include_directories(jtf_closed_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jtf_closed_loop PUBLIC jtf_can jtf_firmware jtf_cia402 jtf_hal_sim jtf_sim jtf_yaml
                      PRIVATE jtf_host_flags)

add_library(jtf_closed_loop_cia402 STATIC
  cia402/drive_power.cpp
  cia402/loopback_drive.cpp
  cia402/sim_drive.cpp
  cia402/sim_drive_sdo.cpp)
target_link_libraries(jtf_closed_loop_cia402 PUBLIC jtf_cia402 jtf_closed_loop jtf_hal_loopback
                      PRIVATE jtf_host_flags)

add_library(jtf_closed_loop_linux STATIC linux/drive.cpp)
target_link_libraries(jtf_closed_loop_linux PUBLIC jtf_closed_loop_cia402 jtf_hal_linux
                      PRIVATE jtf_host_flags)

# The simulated n-joint arm closed around the arm controllers: its YAML, the run.
add_library(jtf_closed_loop_arm STATIC arm_yaml.cpp arm_loop.cpp arm_run.cpp)
target_link_libraries(jtf_closed_loop_arm PUBLIC jtf_sim_arm jtf_arm_control jtf_yaml PRIVATE jtf_host_flags)
# n joint firmwares (servo + robot-bus node) on one simulated arm: jointd --arm.
add_library(jtf_closed_loop_arm_joints STATIC arm_joints.cpp)
target_link_libraries(jtf_closed_loop_arm_joints PUBLIC jtf_can jtf_firmware jtf_hal_sim_arm jtf_closed_loop_arm
                      PRIVATE jtf_host_flags)
