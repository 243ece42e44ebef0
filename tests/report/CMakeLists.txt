brainshift_test(test_report LABELS unit
  SOURCES test_label_statistics.cpp test_label_overlap.cpp test_markups_io.cpp test_landmark_error.cpp
          test_report_tables.cpp test_figures.cpp test_field_of_view.cpp
  LIBS reg_report reg_image brainshift_itk nlohmann_json::nlohmann_json)

# The report on the synthetic phantom (2 mm, oblique grid).
brainshift_test(test_report_phantom LABELS unit
  SOURCES test_phantom_report.cpp
  LIBS reg_report reg_phantom brainshift_itk)
