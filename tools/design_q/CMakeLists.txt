# jtf design_q (in progress).
target_sources(jtf PRIVATE cmd_design_q.cpp)
