# Interfaces only; each backend is a sibling folder (hal/sim is added from the top level).
add_library(jtf_hal INTERFACE)
target_include_directories(jtf_hal INTERFACE ${PROJECT_SOURCE_DIR})
