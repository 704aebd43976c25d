# apps: thin CLI mains. Only code here exits the process.
add_executable(lmm
  lmm_main.cpp
  cli_options.cpp
  render_command.cpp
  compare_command.cpp
  generate_command.cpp
  embree_limit_command.cpp
  figures_command.cpp)
target_link_libraries(lmm PRIVATE lmm_integrators CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# The binary is build/lmm, as README.md promises.
set_target_properties(lmm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
