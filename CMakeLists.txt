cmake_minimum_required(VERSION 3.25)
project(jtf VERSION 0.1.0 LANGUAGES CXX)

# JTF: joint-torque-feedback servo firmware, its simulated joint and host tools.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Host and board builds must compute the same bits: never contract a*b+c into an FMA.
add_compile_options(-ffp-contract=off)

option(JTF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(JTF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Eigen code computes the same bits on the host and on the board (no SSE paths).
add_compile_definitions(EIGEN_DONT_VECTORIZE)

# Flags for the portable core (firmware/, hal/), linked PRIVATE so they do not leak into host
# code: warnings are errors, no exceptions, no RTTI, no heap inside Eigen.
add_library(jtf_core_flags INTERFACE)
target_compile_options(jtf_core_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Werror
  -fno-exceptions -fno-rtti)
target_compile_definitions(jtf_core_flags INTERFACE EIGEN_NO_MALLOC)

add_subdirectory(firmware)
add_subdirectory(hal)

option(JTF_HOST "Build the host side: simulator, tools, tests, benchmarks" ON)
if(JTF_HOST)
  find_package(yaml-cpp REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(sim)
  add_subdirectory(hal/sim)
  add_subdirectory(tools)
  enable_testing()
  add_subdirectory(tests)
endif()
