# Simulated CiA 402 drive (host only): the motor drive on the drive bus, acting on sim::Plant.
# It carries what the CiA 402 tests need: the master (jtf_cia402), the plant (jtf_sim), the
# loopback bus, and the servo core with its sim HAL (jtf_hal_sim) for the closed-loop test.
add_library(jtf_sim_cia402 STATIC
  drive_power.cpp
  sim_drive.cpp
  sim_drive_sdo.cpp)
target_include_directories(jtf_sim_cia402 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jtf_sim_cia402 PUBLIC jtf_cia402 jtf_sim jtf_hal_loopback jtf_firmware jtf_hal_sim)
target_compile_options(jtf_sim_cia402 PRIVATE -Wall -Wextra -Werror)
# The core is built without RTTI, so UBSan's vptr check (it reads the dynamic type's typeinfo)
# cannot check calls on the core's polymorphic classes (loopback::Endpoint, Cia402Master):
# the link fails on the missing typeinfo. Off for this library and what links it (the test).
if(JTF_SANITIZE)
  target_compile_options(jtf_sim_cia402 PUBLIC -fno-sanitize=vptr)
endif()
