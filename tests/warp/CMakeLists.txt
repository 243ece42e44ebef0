brainshift_test(test_warp LABELS unit
  SOURCES test_mesh_warp.cpp test_resample.cpp test_displacement_field_io.cpp test_warp_pipeline.cpp
          test_vacated_gap.cpp
  LIBS reg_warp reg_fem reg_mesh reg_image brainshift_itk OpenMP::OpenMP_CXX)
