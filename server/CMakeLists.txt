# The `mcbench` binary: CLI subcommands (and, later, the HTTP service) over mcb::engine.
add_executable(mcbench
  main.cpp
  cli_args.cpp
  cli_common.cpp
  cli_run.cpp
  cli_calibrate.cpp
  cli_scenarios.cpp
)
target_link_libraries(mcbench PRIVATE mcb::engine nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(mcbench PRIVATE ${PROJECT_SOURCE_DIR}/server ${PROJECT_SOURCE_DIR}/engine/src)
mcb_warnings(mcbench)
set_target_properties(mcbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
