# common/: what every layer may include (constants, header only) and, host only, the one YAML
# reader of every configuration file (jtf_yaml: yaml-cpp, exceptions).
add_library(jtf_common INTERFACE)
target_include_directories(jtf_common INTERFACE ${PROJECT_SOURCE_DIR})

if(JTF_HOST OR JTF_FUZZ)
  add_library(jtf_yaml STATIC yaml_section.cpp)
  target_link_libraries(jtf_yaml PUBLIC jtf_common yaml-cpp PRIVATE jtf_host_flags)
endif()
