# The sanitizers are live (preset host-asan only): a program with one deliberate defect per run
# must end in the sanitizer's report. Built with the tree's sanitizer flags (CMakeLists.txt,
# JTF_SANITIZE) and nothing else (no -Werror: the defects are on purpose).
add_executable(sanitizer_canary canary.cpp)
foreach(case "out_of_bounds;AddressSanitizer: heap-buffer-overflow"
             "signed_overflow;runtime error: signed integer overflow"
             "wrong_dynamic_type;runtime error: member call on address .* which does not point to an object of type .Triangle.")
  list(GET case 0 defect)
  list(GET case 1 report)
  add_test(NAME sanitizer_catches_${defect}
    COMMAND ${CMAKE_COMMAND} -DCANARY=$<TARGET_FILE:sanitizer_canary> -DDEFECT=${defect}
            "-DREPORT=${report}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_report.cmake)
  set_tests_properties(sanitizer_catches_${defect} PROPERTIES LABELS "unit;sanitize")
endforeach()
