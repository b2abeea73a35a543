# bench/: the shared benchmark workloads (adaptune-bench, ../shared/spec/benchmarks.md) and the
# Google Benchmark suite of the simulator (bench_simulate). Included from the top level only when
# ADAPTUNE_BUILD_BENCH=ON and the benchmark package is found. See docs/benchmarks.md.
add_executable(adaptune-bench adaptune_bench.cc)
target_link_libraries(adaptune-bench PRIVATE adaptune_models adaptune_identify)
target_compile_definitions(adaptune-bench PRIVATE
  ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}")

add_executable(bench_simulate simulate_bench.cc)
target_link_libraries(bench_simulate PRIVATE adaptune_models benchmark::benchmark)

# Stages of `adaptune identify` on the EMPS data (docs/benchmarks.md, "identify idim").
add_executable(bench_identify identify_bench.cc)
target_link_libraries(bench_identify PRIVATE adaptune_identify benchmark::benchmark)
target_compile_definitions(bench_identify PRIVATE
  ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}")
