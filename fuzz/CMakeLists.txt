# libFuzzer targets for every decoder of received frames (clang only: preset "fuzz").
# Each also runs briefly as a ctest (label fuzz); tools/run.sh fuzz runs them longer.
function(jtf_fuzz name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-rtti -fno-exceptions)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME ${name} COMMAND ${name} -runs=200000 -max_len=4096 -seed=1)
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

jtf_fuzz(fuzz_joint_node jtf_can jtf_hal_loopback)
jtf_fuzz(fuzz_cia402_master jtf_cia402 jtf_hal_loopback)
