# Report layer: statistics, overlap, tables, markups and figures. It sees images, points
# and numbers only (no fem/mesh dependency); ITK stays private.
add_library(reg_report STATIC
  field_of_view.cpp
  figures.cpp
  label_overlap.cpp
  label_statistics.cpp
  landmark_error.cpp
  markups_io.cpp
  registration_figures.cpp
  report_tables.cpp
  structure_report.cpp
  tsv_table.cpp)
target_link_libraries(reg_report PUBLIC reg_core PRIVATE reg_image brainshift_itk nlohmann_json::nlohmann_json)
brainshift_target_defaults(reg_report)
