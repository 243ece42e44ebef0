# Warp layer: dense resampling field from a solved mesh (Eigen + OpenMP), ITK resampling
# and displacement-field files (ITK stays private).
add_library(reg_warp STATIC
  displacement_field_io.cpp
  huge_pages.cpp
  mesh_warp.cpp
  resample.cpp)
target_include_directories(reg_warp PUBLIC ${PROJECT_SOURCE_DIR}/libreg)
target_link_libraries(reg_warp PUBLIC reg_core PRIVATE reg_image brainshift_itk OpenMP::OpenMP_CXX)
brainshift_target_defaults(reg_warp)
