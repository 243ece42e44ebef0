brainshift_test(test_image LABELS unit
  SOURCES test_image_io.cpp test_segmentation_io.cpp
  LIBS reg_image)
