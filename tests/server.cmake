# HTTP service tests: the store (unit) and the running service over real HTTP (e2e).
add_library(mcb_server_test_support STATIC server/server_test_support.cpp)
target_link_libraries(mcb_server_test_support PUBLIC mcb_server)
target_include_directories(mcb_server_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests/server
                                                          ${PROJECT_SOURCE_DIR}/tests
                                                          ${PROJECT_SOURCE_DIR}/engine/src)
# The mcbench the service tests start (`mcbench serve`) and whose `worker` runs their jobs: this
# build's, or the one MCB_TEST_MCBENCH names. scripts/ci-hardening.sh's TSan stage names the
# ASan build's (the same compiler and -O1, so the same results): the service under test runs
# inside the test binary (TSan-built), the runner in the workers is TSan-checked in-process by
# mcb_runner_e2e_tests, so that stage need not build the command-line program a third time.
set(MCB_TEST_MCBENCH "" CACHE FILEPATH "mcbench binary for the service tests (default: this build's)")
if(MCB_TEST_MCBENCH)
  set(mcb_test_mcbench ${MCB_TEST_MCBENCH})
else()
  set(mcb_test_mcbench ${PROJECT_BINARY_DIR}/mcbench)
endif()
target_compile_definitions(mcb_server_test_support PRIVATE MCB_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                                           MCB_TEST_MCBENCH="${mcb_test_mcbench}")
mcb_warnings(mcb_server_test_support)

mcb_add_test(mcb_server_tests
  server/job_store_test.cpp
  server/worker_protocol_test.cpp
  server/store_open_test.cpp
  LIBS mcb_server_test_support nlohmann_json::nlohmann_json
)
mcb_add_test(mcb_server_integration_tests
  server/api_test.cpp
  server/jobs_lifecycle_test.cpp
  server/restart_test.cpp
  server/worker_isolation_test.cpp
  server/api_input_test.cpp
  LIBS mcb_server_test_support
  LABELS e2e
)
if(NOT MCB_TEST_MCBENCH)
  add_dependencies(mcb_server_integration_tests mcbench)
endif()

mcb_add_test(mcb_plugin_service_tests
  server/plugin_service_test.cpp
  server/plugin_probe_test.cpp
  LIBS mcb_server_test_support
  LABELS e2e
)
target_compile_definitions(mcb_plugin_service_tests PRIVATE
                           MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}"
                           MCB_EXAMPLE_PLUGIN_DIR="${MCB_EXAMPLE_PLUGIN_DIR}")
add_dependencies(mcb_plugin_service_tests mcbench mcb_test_plugins mcb_example_plugins)

# Issue 13 (reliability, service half): connections, storage faults, retention, the soak.
mcb_add_test(mcb_server_reliability_tests
  server/connections_test.cpp
  server/storage_fault_test.cpp
  server/retention_test.cpp
  server/soak_test.cpp
  server/api_fixes_test.cpp
  LIBS mcb_server_test_support nlohmann_json::nlohmann_json
  LABELS e2e
)
# api_fixes_test runs a job of the slow_step plugin (tests/plugins/) for Retry-After.
target_compile_definitions(mcb_server_reliability_tests PRIVATE MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}")
add_dependencies(mcb_server_reliability_tests mcbench mcb_test_plugins)
# The dashboard's routes (static files, plots, comparisons, traces, the map image; issue #11).
mcb_add_test(mcb_dashboard_service_tests
  server/dashboard_routes_test.cpp
  server/trace_routes_test.cpp
  LIBS mcb_server_test_support
  LABELS e2e
)
target_compile_definitions(mcb_dashboard_service_tests PRIVATE MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}")
add_dependencies(mcb_dashboard_service_tests mcbench mcb_test_plugins)
