add_executable(brainshift
  brainshift/main.cpp
  brainshift/cmd_phantom.cpp
  brainshift/cmd_mesh.cpp
  brainshift/cmd_solve.cpp
  brainshift/cmd_register.cpp
  brainshift/cmd_stages.cpp
  brainshift/progress_bar.cpp)
target_compile_definitions(brainshift PRIVATE BRAINSHIFT_VERSION="${PROJECT_VERSION}")
target_link_libraries(brainshift PRIVATE reg_phantom_io reg_intraop reg_image reg_mesh reg_pipeline CLI11::CLI11
  nlohmann_json::nlohmann_json)
brainshift_target_defaults(brainshift)
# The binary lives at build/brainshift so that tools/demo and the README can name one path.
set_target_properties(brainshift PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_subdirectory(bench)
