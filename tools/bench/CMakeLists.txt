# Benchmarks: programs that print tables and write CSV; never run as tests.
add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE reg_mesh reg_phantom)
brainshift_target_defaults(bench_mesh)
include(CMakeLists-fem.txt)
add_executable(bench_solve bench_solve.cpp)
target_link_libraries(bench_solve PRIVATE reg_pipeline reg_phantom_io)
brainshift_target_defaults(bench_solve)
add_executable(bench_warp bench_warp.cpp)
target_link_libraries(bench_warp PRIVATE reg_warp reg_fem reg_mesh reg_phantom brainshift_itk OpenMP::OpenMP_CXX)
brainshift_target_defaults(bench_warp)

# Shared truth metrics of the side-by-side benchmarks: any predicted resampling field scored
# against a synthetic case's truth (COG errors, Dice, HD95, field error, landmark TRE).
add_library(bench_case_metrics STATIC case_metrics.cpp)
target_include_directories(bench_case_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_case_metrics PUBLIC reg_core reg_report PRIVATE reg_image reg_warp)
brainshift_target_defaults(bench_case_metrics)
# brainshift vs elastix B-spline registration on one case (needs the elastix Debian package at run time).
add_executable(bench_elastix bench_elastix.cpp)
target_link_libraries(bench_elastix PRIVATE bench_case_metrics reg_pipeline reg_intraop reg_phantom_io reg_image
  reg_warp brainshift_itk OpenMP::OpenMP_CXX)
target_compile_definitions(bench_elastix PRIVATE BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
brainshift_target_defaults(bench_elastix)
# Speed against error: brainshift register over a sweep of model choices on one synthetic case.
add_executable(bench_register bench_register.cpp)
target_link_libraries(bench_register PRIVATE bench_case_metrics reg_warp reg_core)
target_compile_definitions(bench_register PRIVATE BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BRAINSHIFT_EXECUTABLE="$<TARGET_FILE:brainshift>")
add_dependencies(bench_register brainshift)
brainshift_target_defaults(bench_register)
