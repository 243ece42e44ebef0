# Benchmarks: programs that print tables and write CSV; never run as tests.
add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE reg_mesh reg_phantom)
brainshift_target_defaults(bench_mesh)
include(CMakeLists-fem.txt)
add_executable(bench_solve bench_solve.cpp)
target_link_libraries(bench_solve PRIVATE reg_pipeline reg_phantom_io)
brainshift_target_defaults(bench_solve)
