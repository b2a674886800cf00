add_executable(jtf jtf/main.cpp jtf/svg_plot.cpp)
target_include_directories(jtf PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(jtf PRIVATE jtf_experiments CLI11::CLI11)
target_compile_options(jtf PRIVATE -Wall -Wextra -Werror)

add_executable(jtf_bench bench/bench_main.cpp)
target_link_libraries(jtf_bench PRIVATE jtf_hal_sim benchmark::benchmark)
