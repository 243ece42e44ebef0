# Pipeline: scene files and the jobs that chain the stages (mesh → solve → outputs).
add_library(reg_pipeline STATIC
  contact_surface.cpp
  intraop_evidence.cpp
  json_reader.cpp
  label_roles.cpp
  output_staging.cpp
  register_job.cpp
  register_summary.cpp
  registration_scene.cpp
  result_fields.cpp
  scene.cpp
  report_job.cpp
  solve_job.cpp
  solver_run.cpp
  void_mapping.cpp
  warp_job.cpp)
target_link_libraries(reg_pipeline PUBLIC reg_core reg_materials reg_mesh reg_fem reg_image reg_warp reg_report
  nlohmann_json::nlohmann_json)
brainshift_target_defaults(reg_pipeline)
