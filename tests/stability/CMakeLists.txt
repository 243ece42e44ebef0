# Hard cases of the solvers and jobs: each ends with a checked result, a clear InputError
# or a solver status — never a crash, a NaN or a half-written output directory.
brainshift_test(test_stability LABELS stability
  SOURCES test_hard_materials.cpp test_sliver_mesh.cpp test_solver_failures.cpp
  LIBS reg_fem)
# Through the jobs and the CLI (writes output directories; meshes the phantom at 8 mm).
brainshift_test(test_stability_pipeline LABELS stability
  SOURCES test_pipeline_failures.cpp test_phantom_extremes.cpp test_input_limits.cpp test_hostile_inputs.cpp
    test_disk_full.cpp
  LIBS reg_pipeline reg_phantom_io)
target_compile_definitions(test_stability_pipeline PRIVATE BRAINSHIFT_BIN="$<TARGET_FILE:brainshift>")
add_dependencies(test_stability_pipeline brainshift)
