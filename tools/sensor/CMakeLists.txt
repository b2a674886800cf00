# jtf sensor (in progress).
target_sources(jtf PRIVATE cmd_sensor.cpp)
