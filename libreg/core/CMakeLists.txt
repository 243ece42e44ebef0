add_library(reg_core STATIC
  atomic_write.cpp
  available_memory.cpp
  input_file.cpp
  memory_file.cpp
  image_geometry_check.cpp
  morton.cpp
  node_selection.cpp
  tet_mesh.cpp
  thread_count.cpp)
target_include_directories(reg_core PUBLIC ${PROJECT_SOURCE_DIR}/libreg)
target_link_libraries(reg_core PUBLIC Eigen3::Eigen)
brainshift_target_defaults(reg_core)
