add_library(reg_image STATIC
  gzip_check.cpp
  image_io.cpp
  library_messages.cpp
  label_table.cpp
  labelmap.cpp
  segmentation_io.cpp)
find_package(ZLIB REQUIRED)  # raw NIfTI voxel check (the NIfTI reader zeroes NaN/Inf), gzip integrity
target_link_libraries(reg_image PUBLIC reg_core PRIVATE brainshift_itk ZLIB::ZLIB)
brainshift_target_defaults(reg_image)
