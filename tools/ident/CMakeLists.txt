# jtf ident (in progress).
target_sources(jtf PRIVATE cmd_ident.cpp)
