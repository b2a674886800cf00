# jtf ident: Welch spectral densities, Sanathanan-Koerner rational fits, the eq. 29 chain.
target_sources(jtf PRIVATE cmd_ident.cpp)
target_link_libraries(jtf PRIVATE jtf_ident)

add_library(jtf_ident STATIC welch.cpp rational_fit.cpp ident.cpp)
target_link_libraries(jtf_ident PUBLIC jtf_tools_lib Eigen3::Eigen PRIVATE jtf_host_flags)
