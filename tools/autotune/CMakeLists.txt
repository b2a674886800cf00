# jtf autotune (in progress).
target_sources(jtf PRIVATE cmd_autotune.cpp)
