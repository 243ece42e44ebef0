add_library(reg_image STATIC
  image_io.cpp
  labelmap.cpp
  segmentation_io.cpp)
target_link_libraries(reg_image PUBLIC reg_core PRIVATE brainshift_itk)
brainshift_target_defaults(reg_image)
