# The board's cross toolchain: Debian's gcc-arm-none-eabi (GCC 12) with newlib-nano, for the
# STM32F405 (Cortex-M4F: single-precision FPU, hard-float ABI). Used by the presets `board` and
# `pil` (CMakePresets.json); only the portable core, hal/stm32f405, board/ and pil/ are built.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the board image")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the board image")
# No linkable runtime for CMake's compiler checks: they build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(JTF_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# -ffp-contract=off (also added by the top-level CMakeLists): the board computes the host's bits.
# EIGEN_NO_MALLOC, NDEBUG: any Eigen code is fixed-size and its asserts (fprintf, malloc) gone.
set(CMAKE_CXX_FLAGS_INIT "${JTF_CPU_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics \
-ffunction-sections -fdata-sections -ffp-contract=off -DEIGEN_NO_MALLOC -DNDEBUG")
set(CMAKE_C_FLAGS_INIT "${JTF_CPU_FLAGS} -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_ASM_FLAGS_INIT "${JTF_CPU_FLAGS}")
# nano specs (newlib-nano), nosys (no syscalls), our own startup (board/startup.cpp) instead of
# crt0, unused sections dropped. The linker script (board/) gives the heap no room at all.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${JTF_CPU_FLAGS} --specs=nano.specs --specs=nosys.specs -nostartfiles -Wl,--gc-sections")
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "board: optimised for the tick")
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Os" CACHE STRING "board: optimised for size")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
