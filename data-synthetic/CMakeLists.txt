# The phantom generator needs only Eigen (reg_phantom); writing a case uses the image layer.
add_library(reg_phantom STATIC phantom.cpp)
target_include_directories(reg_phantom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reg_phantom PUBLIC reg_core PRIVATE OpenMP::OpenMP_CXX)
brainshift_target_defaults(reg_phantom)

add_library(reg_phantom_io STATIC phantom_writer.cpp)
target_link_libraries(reg_phantom_io PUBLIC reg_phantom PRIVATE reg_image nlohmann_json::nlohmann_json)
brainshift_target_defaults(reg_phantom_io)
