# CiA 402 master of the motor drive on the drive bus (CANopen subset: NMT, SYNC, PDO, SDO
# expedited, heartbeat consumer). Portable: built with the core's flags.
add_library(jtf_cia402 STATIC
  canopen_frames.cpp
  cia402_master.cpp
  cia402_state.cpp
  sdo_client.cpp)
target_include_directories(jtf_cia402 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jtf_cia402 PUBLIC jtf_hal PRIVATE jtf_core_flags)
