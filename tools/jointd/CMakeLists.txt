add_executable(jointd main.cpp drive.cpp)
target_include_directories(jointd PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(jointd PRIVATE jtf_can jtf_hal_sim jtf_hal_linux jtf_sim_cia402 CLI11::CLI11)
target_compile_options(jointd PRIVATE -Wall -Wextra -Werror)
