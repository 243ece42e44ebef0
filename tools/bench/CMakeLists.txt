# Benchmarks: programs that print tables and write CSV; never run as tests.

# Their command lines: CLI11, as the brainshift CLI.
add_library(bench_cli STATIC parse_command_line.cpp)
target_include_directories(bench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_cli PUBLIC CLI11::CLI11)
brainshift_target_defaults(bench_cli)
# Timed child processes (wall, CPU, peak memory) and the process's own CPU time.
add_library(bench_process STATIC timed_process.cpp)
target_include_directories(bench_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_process PUBLIC reg_core)
brainshift_target_defaults(bench_process)

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE bench_cli reg_mesh reg_phantom)
brainshift_target_defaults(bench_mesh)
include(CMakeLists-fem.txt)
add_executable(bench_solve bench_solve.cpp)
target_link_libraries(bench_solve PRIVATE bench_cli reg_pipeline reg_phantom_io)
brainshift_target_defaults(bench_solve)
add_executable(bench_warp bench_warp.cpp)
target_link_libraries(bench_warp PRIVATE bench_cli bench_process reg_warp reg_fem reg_mesh reg_phantom brainshift_itk
  OpenMP::OpenMP_CXX)
brainshift_target_defaults(bench_warp)

# Shared truth metrics of the side-by-side benchmarks: any predicted resampling field scored
# against a synthetic case's truth (COG errors, Dice, HD95, field error, landmark TRE).
add_library(bench_case_metrics STATIC case_metrics.cpp)
target_include_directories(bench_case_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_case_metrics PUBLIC reg_core reg_report PRIVATE reg_image reg_warp)
brainshift_target_defaults(bench_case_metrics)
# elastix + transformix on a case, scored by the metrics above (bench_elastix and bench_register's peer).
add_library(bench_elastix_runner STATIC elastix_runner.cpp)
target_link_libraries(bench_elastix_runner PUBLIC bench_case_metrics PRIVATE bench_process reg_warp)
brainshift_target_defaults(bench_elastix_runner)
# brainshift vs elastix B-spline registration on one case (needs the elastix Debian package at run time).
add_executable(bench_elastix bench_elastix.cpp)
target_link_libraries(bench_elastix PRIVATE bench_cli bench_elastix_runner bench_process reg_pipeline reg_intraop
  reg_phantom_io reg_image reg_warp brainshift_itk OpenMP::OpenMP_CXX)
target_compile_definitions(bench_elastix PRIVATE BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
brainshift_target_defaults(bench_elastix)
# Speed against error: brainshift register over a sweep of model choices on one synthetic case
# (the sweep's configurations and runs, and its tables, are a library for their tests).
add_library(bench_register_sweep STATIC register_sweep.cpp register_tables.cpp)
target_link_libraries(bench_register_sweep PUBLIC bench_case_metrics PRIVATE bench_elastix_runner bench_process
  reg_warp reg_core nlohmann_json::nlohmann_json)
target_compile_definitions(bench_register_sweep PRIVATE BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
brainshift_target_defaults(bench_register_sweep)
add_executable(bench_register bench_register.cpp)
target_link_libraries(bench_register PRIVATE bench_cli bench_register_sweep reg_core)
target_compile_definitions(bench_register PRIVATE BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BRAINSHIFT_EXECUTABLE="$<TARGET_FILE:brainshift>")
add_dependencies(bench_register brainshift)
brainshift_target_defaults(bench_register)
