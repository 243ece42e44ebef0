# tools/bench/case_metrics: the truth metrics shared by the side-by-side benchmarks.
brainshift_test(test_bench_metrics LABELS unit
  SOURCES test_case_metrics.cpp
  LIBS bench_case_metrics reg_image reg_warp reg_report)
# tools/bench's timed child processes, elastix runner, and bench_register's sweep and tables.
brainshift_test(test_bench_process LABELS unit
  SOURCES test_timed_process.cpp
  LIBS bench_process reg_core)
brainshift_test(test_bench_elastix_runner LABELS unit
  SOURCES test_elastix_runner.cpp
  LIBS bench_elastix_runner reg_core)
brainshift_test(test_bench_register_sweep LABELS unit
  SOURCES test_register_sweep.cpp
  LIBS bench_register_sweep)
