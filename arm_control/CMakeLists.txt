# The arm controllers (host only; the n-joint arm): the rotor half-model of eq. 9, JTF inverse dynamics
# (eq. 10), adaptive JTF (eqs. 15-17, 25) and a PD for comparison. Eigen with a fixed maximum
# size (7 joints): the control step allocates nothing. Includes only common/ and arm_control/.
add_library(jtf_arm_control STATIC rotor_model.cpp jtf_inverse_dynamics.cpp adaptive_jtf.cpp
            adaptive_twists.cpp)
target_include_directories(jtf_arm_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jtf_arm_control PUBLIC Eigen3::Eigen PRIVATE jtf_host_flags)
