# The engine: a library with no network code, split by concept into component libraries
# that follow the folders (core <- stats <- runner <- gate; runner <- rail, planar <- robots;
# plugin above the robots) and together form mcb::engine.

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

# Robot-independent core: random streams and the ziggurat normals, errors, data root and cache, angles, CSV, JSON spec
# field reading, the SIMD dispatch.
add_library(mcb_core STATIC
  src/core/random.cpp
  src/core/input_error.cpp
  src/core/printable.cpp
  src/core/data_root.cpp
  src/core/sha256.cpp
  src/core/sha256_blocks.cpp
  src/core/philox_blocks.cpp
  src/core/ziggurat.cpp
  src/core/file_read.cpp
  src/core/csv_table.cpp
  src/core/field_reader.cpp
  src/core/json_locate.cpp
  src/core/simd_dispatch.cpp
  src/core/disk_cache.cpp
)
mcb_engine_component(mcb_core)
target_link_libraries(mcb_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

# Statistics: summaries, chi-square, per-step records and per-trial metrics, the metric table.
add_library(mcb_stats STATIC
  src/stats/summary.cpp
  src/stats/chi_square.cpp
  src/stats/trial_metrics.cpp
  src/stats/metric_table.cpp
  src/stats/consistency.cpp
  src/stats/map_metrics.cpp
  src/stats/distance_transform.cpp
  src/stats/trajectory_error.cpp
  src/stats/robust.cpp
)
mcb_engine_component(mcb_stats)
target_link_libraries(mcb_stats PUBLIC mcb_core)

# The robot-independent estimator vocabulary (belief, the lost rule); headers only.
add_library(mcb_estimator INTERFACE)
target_include_directories(mcb_estimator INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcb_estimator INTERFACE mcb_core mcb_stats)

# Job spec parsing, sweep expansion, the filter and parameter tables, the parallel Monte Carlo
# runner, results, traces and comparisons. Never includes a robot: it reaches the robots only
# through the seam in src/runner/point_builder.h, whose robot-naming side (BuildRobotPoint,
# FilterRegistry::BuiltIn) is mcb_robots, linked here at link time only.
add_library(mcb_runner STATIC
  src/runner/param_table.cpp
  src/runner/bound_params.cpp
  src/runner/filter_type.cpp
  src/runner/sweep.cpp
  src/runner/sensitivity_design.cpp
  src/runner/filter_listing.cpp
  src/runner/scenario_catalog.cpp
  src/runner/trial_map.cpp
  src/runner/job_spec.cpp
  src/runner/monte_carlo.cpp
  src/runner/result_json.cpp
  src/runner/trace.cpp
  src/runner/comparison.cpp
)
mcb_engine_component(mcb_runner)
target_link_libraries(mcb_runner PUBLIC mcb_core mcb_stats
                                 PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(mcb_runner PRIVATE MCB_VERSION="${PROJECT_VERSION}"
                                              MCB_GIT_REVISION="${MCB_GIT_REVISION}"
                                              MCB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# The regression gate (above the runner: it compares runner results).
add_library(mcb_gate STATIC
  src/gate/gate_options.cpp
  src/gate/two_sample.cpp
  src/gate/gate.cpp
  src/gate/gate_report.cpp
)
mcb_engine_component(mcb_gate)
target_link_libraries(mcb_gate PUBLIC mcb_runner mcb_stats mcb_core
                               PRIVATE nlohmann_json::nlohmann_json)

# Each robot's code together, above the robot-independent core.
include(rail.cmake)
include(planar.cmake)

# The robot tables (src/robots/registry.cpp): the one place that names every robot.
add_library(mcb_robots STATIC
  src/robots/registry.cpp
)
mcb_engine_component(mcb_robots)
target_link_libraries(mcb_robots PUBLIC mcb_rail mcb_planar mcb_runner
                                 PRIVATE nlohmann_json::nlohmann_json)
# The runner calls the seam's definitions in mcb_robots (a link-time edge only; no include).
target_link_libraries(mcb_runner INTERFACE mcb_robots)

include(plugin.cmake)

add_library(mcb_engine INTERFACE)
target_link_libraries(mcb_engine INTERFACE mcb_plugin mcb_gate mcb_robots mcb_rail mcb_planar
                                           mcb_runner mcb_estimator mcb_stats mcb_core)
add_library(mcb::engine ALIAS mcb_engine)

# Plots and reports: Vega-Lite specs of results, traces and gate comparisons, and the offline
# HTML report (above the gate; no network code: the server serves what these build).
add_library(mcb_report STATIC
  src/report/plot_json.cpp
  src/report/metric_rows.cpp
  src/report/band_plot.cpp
  src/report/errorbar_plot.cpp
  src/report/forest_plot.cpp
  src/report/heatmap_plot.cpp
  src/report/morris_plot.cpp
  src/report/tornado_plot.cpp
  src/report/distribution_plot.cpp
  src/report/timing_plot.cpp
  src/report/result_plots.cpp
  src/report/trace_plots.cpp
  src/report/paired_plot.cpp
  src/report/report_html.cpp
)
mcb_engine_component(mcb_report)
target_link_libraries(mcb_report PUBLIC mcb_gate mcb_runner mcb_stats mcb_core
                                 PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(mcb_engine INTERFACE mcb_report)
