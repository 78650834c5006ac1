# Tests mirror engine/: tests/engine/<area>/<file>_test.cpp. Labels: unit (fast), statistical
# (Monte Carlo checks, slower), e2e (whole runs over the recorded data, the CLI binary).
# The fuzzers need coverage instrumentation only in the code they drive (the engine and the
# server, built before this directory). It costs about a fifth of a file's compile time (22%
# on server/serve/api_routes.cpp, clang 14, ASan+UBSan -O1), for nothing in a test.
if(MCB_FUZZ)
  get_directory_property(test_options COMPILE_OPTIONS)
  list(REMOVE_ITEM test_options -fsanitize=fuzzer-no-link)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${test_options}")
endif()

mcb_add_test(mcb_core_tests
  engine/core/random_test.cpp
  engine/core/data_root_test.cpp
  engine/core/disk_cache_test.cpp
  engine/core/sha256_blocks_test.cpp
  engine/core/philox_blocks_test.cpp
  engine/core/csv_table_test.cpp
  engine/core/file_read_test.cpp
  engine/core/field_reader_test.cpp
  engine/core/printable_test.cpp
  engine/runner/bound_params_test.cpp
  engine/stats/summary_test.cpp
  engine/stats/trial_metrics_test.cpp
  engine/stats/metric_table_test.cpp
  engine/stats/pcrlb_test.cpp
  engine/stats/consistency_test.cpp
)

include(rail.cmake)
include(planar.cmake)
include(plugins.cmake)
include(runner.cmake)
include(server.cmake)
include(gate.cmake)
include(sdk.cmake)
include(slurm.cmake)
add_subdirectory(fuzz)

# engine/'s folders form layers (DESIGN.md, Architecture): no include cycle, no upward edge.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_layers
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-include-layers.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS unit)
include(report.cmake)
include(web.cmake)

# ctest -j starts tests in descending order of cost, which it learns only from earlier runs in the
# same build directory: in a new one (CI, a newcomer's first `make test`) it would start them in
# declaration order, and the slowest (the browser views, the soak, the SDK build) late, at the
# tail of the run. ctest_costs.txt holds the slowest tests' seconds (`name runs seconds`, from a
# `ctest -j2` on 2 cores); it seeds the cost file when the build has none, and ctest keeps it
# up to date from then on.
set(mcb_cost_file ${PROJECT_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${mcb_cost_file})
  configure_file(ctest_costs.txt ${mcb_cost_file} COPYONLY)
endif()
