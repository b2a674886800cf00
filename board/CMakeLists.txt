# The board's runtime (startup.cpp: vector table and reset; stm32f405.ld: memory and layout;
# semihosting for the PIL image) and jtf_board_image(), which links an image and writes its
# .bin, .hex, map and size report next to it.
add_library(jtf_board_startup OBJECT startup.cpp)
target_link_libraries(jtf_board_startup PRIVATE jtf_core_flags jtf_stm32f405_registers)
add_library(jtf_board_semihosting STATIC semihosting.cpp)
target_link_libraries(jtf_board_semihosting PRIVATE jtf_core_flags)

set(JTF_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld CACHE INTERNAL "")

#   jtf_board_image(<name> <sources>... LINK <libraries>...)  ->  bin/<name>.elf, .bin, .hex
function(jtf_board_image name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LINK")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:jtf_board_startup>)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${name}.elf LINK_DEPENDS ${JTF_LINKER_SCRIPT})
  target_link_libraries(${name} PRIVATE ${arg_LINK} jtf_core_flags jtf_stm32f405_registers)
  target_link_options(${name} PRIVATE -T${JTF_LINKER_SCRIPT}
                      -Wl,-Map=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.map -Wl,--print-memory-usage)
  set(elf ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.elf)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary ${elf} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex ${elf} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.hex
    COMMAND ${CMAKE_SIZE} -A -x ${elf} > ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}.size.txt
    COMMAND ${CMAKE_SIZE} ${elf}
    VERBATIM)
endfunction()

if(JTF_TARGET STREQUAL "board")
  jtf_board_image(jtf-board main.cpp
                  LINK jtf_can jtf_cia402 jtf_firmware jtf_stm32f405_drivers jtf_stm32f405_bxcan
                       jtf_stm32f405_flash)
  add_test(NAME board_image COMMAND ${PROJECT_SOURCE_DIR}/tests/board/check_image.sh
                                    ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/jtf-board.elf)
  add_test(NAME board_heap_does_not_link
           COMMAND ${PROJECT_SOURCE_DIR}/tests/board/heap_does_not_link.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(board_image board_heap_does_not_link PROPERTIES LABELS board)
endif()
