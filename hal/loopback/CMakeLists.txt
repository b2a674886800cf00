# In-process CAN bus for frame-level tests (portable: no heap, no exceptions).
add_library(jtf_hal_loopback STATIC loopback_bus.cpp)
target_link_libraries(jtf_hal_loopback PUBLIC jtf_hal PRIVATE jtf_core_flags)
