# Google Benchmark micro-benchmarks (`make bench`).
add_executable(mcb_bench
  runner_bench.cpp
)
target_link_libraries(mcb_bench PRIVATE mcb::engine benchmark::benchmark)
target_include_directories(mcb_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
mcb_warnings(mcb_bench)
