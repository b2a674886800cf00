include(GoogleTest)

# One executable per area; each test is its own ctest entry.
function(jtf_test name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

jtf_test(test_biquad jtf_firmware)
jtf_test(test_firmware jtf_firmware)
jtf_test(test_plant jtf_sim)
jtf_test(test_rig_config jtf_rig)
jtf_test(test_servo_sim jtf_hal_sim)
jtf_test(test_experiments jtf_experiments)

# The command line: exit codes and the JSON keys.
add_test(NAME cli_rejects_bad_input
  COMMAND ${CMAKE_COMMAND} -DJTF=$<TARGET_FILE:jtf> -DSRC=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)

# Host tools: each suite is registered once its file exists (tools/<tool>/ defines the library).
foreach(pair test_sensor_tools:jtf_sensor test_ident:jtf_ident test_design_q:jtf_design_q
             test_autotune:jtf_autotune test_cia402:jtf_sim_cia402 test_can_protocol:jtf_can_sim)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 library)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    jtf_test(${name} ${library})
    target_compile_definitions(${name} PRIVATE JTF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

# SocketCAN integration (label socketcan): natively when the kernel has vcan, otherwise inside a
# QEMU guest that has it (tools/vcan-run.sh, docs/socketcan.md). They share vcan0/vcan1 when
# native, hence the lock.
foreach(script socketcan_smoke socketcan_jointd socketcan_canopen socketcan_autotune)
  add_test(NAME ${script}
    COMMAND ${PROJECT_SOURCE_DIR}/tools/vcan-run.sh ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh)
  set_tests_properties(${script} PROPERTIES LABELS socketcan RESOURCE_LOCK vcan TIMEOUT 600
    ENVIRONMENT "JTF_BIN=${CMAKE_BINARY_DIR}/bin")
endforeach()
