# tools/bench/case_metrics: the truth metrics shared by the side-by-side benchmarks.
brainshift_test(test_bench_metrics LABELS unit
  SOURCES test_case_metrics.cpp
  LIBS bench_case_metrics reg_image reg_warp reg_report)
