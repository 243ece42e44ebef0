# Warp layer: dense resampling field from a solved mesh (Eigen + OpenMP), the vacated gap
# (surface projection from mesh/), ITK resampling and displacement-field files (ITK stays
# private).
add_library(reg_warp STATIC
  displacement_field_io.cpp
  h5_transform_image.cpp
  huge_pages.cpp
  mesh_warp.cpp
  resample.cpp
  vacated_gap.cpp)
target_include_directories(reg_warp PUBLIC ${PROJECT_SOURCE_DIR}/libreg)
target_link_libraries(reg_warp PUBLIC reg_core reg_mesh PRIVATE reg_image brainshift_itk OpenMP::OpenMP_CXX)
brainshift_target_defaults(reg_warp)
# HDF5 (libhdf5-dev, which ITK's own -dev package needs) directly: .h5 transform files are
# built in memory (h5_transform_image.cpp), and HDF5's automatic error printing is switched
# off (a bad .h5 is reported by our message alone).
find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(reg_warp SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(reg_warp PRIVATE ${HDF5_C_LIBRARIES})
