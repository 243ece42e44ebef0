# Pipeline: scene files and the jobs that chain the stages (mesh → solve → outputs).
add_library(reg_pipeline STATIC
  json_reader.cpp
  result_fields.cpp
  scene.cpp
  solve_job.cpp)
target_link_libraries(reg_pipeline PUBLIC reg_core reg_materials reg_mesh reg_fem reg_image
  nlohmann_json::nlohmann_json)
brainshift_target_defaults(reg_pipeline)
