# The joint's CAN protocol on the robot bus (portable, part of the board image).
add_library(jtf_can STATIC protocol.cpp joint_node.cpp node_params.cpp saved_params.cpp)
target_link_libraries(jtf_can PUBLIC jtf_firmware jtf_hal PRIVATE jtf_core_flags)
