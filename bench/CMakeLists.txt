# Google Benchmark micro-benchmarks (`make bench`): particle filter kernels over N = 1e2..1e6,
# the rail EKF step, and whole trials of every bundled scenario.
add_executable(mcb_bench
  runner_bench.cpp
  particles_bench.cpp
  filters_bench.cpp
)
target_link_libraries(mcb_bench PRIVATE mcb::engine benchmark::benchmark)
target_include_directories(mcb_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
mcb_warnings(mcb_bench)
