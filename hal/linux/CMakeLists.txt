# The Linux backend: SocketCAN and the fixed-rate loop runner (host programs jointd, jointctl).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
add_library(jtf_hal_linux STATIC socketcan.cpp loop_runner.cpp)
target_link_libraries(jtf_hal_linux PUBLIC jtf_hal PRIVATE PkgConfig::SOCKETCAN)
target_link_libraries(jtf_hal_linux PRIVATE jtf_host_flags)
