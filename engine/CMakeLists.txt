# The engine: a library with no network code, split by concept into component libraries
# (core <- rail, planar <- runner) that together form mcb::engine.

function(mcb_engine_component name)
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_compile_definitions(${name} PRIVATE MCB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Results must not depend on the CPU (DESIGN.md, Determinism): never contract a * b + c into a
  # fused multiply-add (GCC contracts by default in C++ whenever the ISA has FMA, which AVX-512
  # implies). Let the vectoriser if-convert selects and inline sqrt (FP exceptions and errno are
  # never inspected; no value changes). No -ffast-math: no reassociation, so reductions keep
  # their written order.
  target_compile_options(${name} PRIVATE -ffp-contract=off -fno-trapping-math -fno-math-errno)
  mcb_warnings(${name})
endfunction()

# Shared vocabulary: random streams, errors, data root, CSV, statistics, spec field reading.
add_library(mcb_core STATIC
  src/core/random.cpp
  src/core/input_error.cpp
  src/core/data_root.cpp
  src/core/sha256.cpp
  src/io/csv_table.cpp
  src/spec/field_reader.cpp
  src/spec/bound_params.cpp
  src/spec/filter_type.cpp
  src/runner/param_table.cpp
  src/stats/summary.cpp
  src/stats/chi_square.cpp
  src/stats/trial_metrics.cpp
  src/stats/metric_table.cpp
)
mcb_engine_component(mcb_core)
target_link_libraries(mcb_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

include(rail.cmake)
include(planar.cmake)
include(plugin.cmake)

# Spec parsing, sweep expansion and the parallel Monte Carlo runner.
add_library(mcb_runner STATIC
  src/spec/sweep.cpp
  src/spec/sensitivity_design.cpp
  src/runner/filter_registry.cpp
  src/runner/filter_listing.cpp
  src/runner/scenario_catalog.cpp
  src/runner/job_spec.cpp
  src/runner/monte_carlo.cpp
  src/runner/result_json.cpp
  src/runner/trace.cpp
  src/runner/comparison.cpp
  src/gate/gate_options.cpp src/gate/two_sample.cpp src/gate/gate.cpp src/gate/gate_report.cpp
)
mcb_engine_component(mcb_runner)
target_link_libraries(mcb_runner PUBLIC mcb_core mcb_rail mcb_planar
                                 PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(mcb_runner PRIVATE MCB_VERSION="${PROJECT_VERSION}"
                                              MCB_GIT_REVISION="${MCB_GIT_REVISION}"
                                              MCB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

add_library(mcb_engine INTERFACE)
target_link_libraries(mcb_engine INTERFACE mcb_runner mcb_plugin mcb_rail mcb_planar mcb_core)
add_library(mcb::engine ALIAS mcb_engine)
