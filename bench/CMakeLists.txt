# bench/: the shared benchmark workloads (adaptune-bench, ../shared/spec/benchmarks.md) and the
# Google Benchmark suite of the simulator (bench_simulate). Included from the top level only when
# ADAPTUNE_BUILD_BENCH=ON and the benchmark package is found. See docs/benchmarks.md.
add_executable(adaptune-bench adaptune_bench.cc)
target_link_libraries(adaptune-bench PRIVATE adaptune_models adaptune_identify adaptune_design)
target_compile_definitions(adaptune-bench PRIVATE
  ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}"
  ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bench_simulate simulate_bench.cc)
target_link_libraries(bench_simulate PRIVATE adaptune_models benchmark::benchmark)

add_executable(bench_output_error bench_output_error.cc)
target_link_libraries(bench_output_error PRIVATE adaptune_identify benchmark::benchmark)
target_compile_definitions(bench_output_error PRIVATE
  ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}")

# Pole analysis (Linearise + AnalysePoles, the 1000-point time sweep); docs/benchmarks.md.
if(TARGET adaptune_design)
  add_executable(bench_poles bench_poles.cc)
  target_link_libraries(bench_poles PRIVATE adaptune_design benchmark::benchmark)
  target_compile_definitions(bench_poles PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Stages of `adaptune identify` on the EMPS data (docs/benchmarks.md, "identify idim").
add_executable(bench_identify identify_bench.cc)
target_link_libraries(bench_identify PRIVATE adaptune_identify benchmark::benchmark)
target_compile_definitions(bench_identify PRIVATE
  ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}")

# Serial-chain dynamics on the 7-joint Panda: RNEA, regressor, M(q), C(q, qd), forward dynamics
# (docs/benchmarks.md, "Serial chain").
add_executable(bench_serial_chain serial_chain_bench.cc)
target_link_libraries(bench_serial_chain PRIVATE adaptune_models benchmark::benchmark)

# The communication cost of a design evaluation across MPI ranks (docs/benchmarks.md, "Scaling
# across ranks"); run with mpirun.
if(TARGET adaptune_mpi)
  add_executable(bench_mpi_exchange mpi_exchange_bench.cc)
  target_link_libraries(bench_mpi_exchange PRIVATE adaptune_mpi MPI::MPI_CXX)
endif()
