# The compile flags of every project target, named once.
#   jtf_host_flags  host code (sim/, closed_loop/, tools/, backends on Linux): warnings as errors
#   jtf_core_flags  the portable core (firmware/, hal/ interfaces, hal/loopback): the host flags,
#                   the strict warnings, no exceptions, no RTTI
# Linked PRIVATE, so they do not leak into what links a library. Both put the source root on
# the include path: every project include is written from there ("firmware/servo.hpp").
add_library(jtf_host_flags INTERFACE)
target_compile_options(jtf_host_flags INTERFACE -Wall -Wextra -Werror)
target_include_directories(jtf_host_flags INTERFACE ${PROJECT_SOURCE_DIR})

add_library(jtf_core_flags INTERFACE)
target_link_libraries(jtf_core_flags INTERFACE jtf_host_flags)
target_compile_options(jtf_core_flags INTERFACE
  -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -fno-exceptions -fno-rtti)
