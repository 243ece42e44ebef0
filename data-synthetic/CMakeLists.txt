# The phantom generator needs only Eigen (reg_phantom); writing a case uses the image layer.
add_library(reg_phantom STATIC phantom.cpp)
target_include_directories(reg_phantom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reg_phantom PUBLIC reg_core PRIVATE OpenMP::OpenMP_CXX)
brainshift_target_defaults(reg_phantom)

add_library(reg_phantom_io STATIC phantom_writer.cpp)
target_link_libraries(reg_phantom_io PUBLIC reg_phantom PRIVATE reg_image nlohmann_json::nlohmann_json)
brainshift_target_defaults(reg_phantom_io)

# The intraop half of a synthetic case: truth solve (mesh, fem), warp, images and files.
add_library(reg_intraop STATIC intraop_options.cpp intraop_presets.cpp intraop_truth.cpp intraop_case.cpp
  intraop_writer.cpp manifold_surface.cpp)
target_link_libraries(reg_intraop PUBLIC reg_phantom reg_mesh reg_fem reg_warp
  PRIVATE reg_image reg_report nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
brainshift_target_defaults(reg_intraop)
