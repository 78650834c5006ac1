# The `mcbench` binary: CLI subcommands (and, later, the HTTP service) over mcb::engine.
# The HTTP service (serve/): a static library so the server tests link the same code.
find_package(ZLIB REQUIRED)  # png_writer.cpp: the lab map as PNG for the dashboard
add_library(mcb_server STATIC
  serve/sqlite_db.cpp
  serve/store_schema.cpp
  serve/job_store.cpp
  serve/event_log.cpp
  serve/trial_writer.cpp
  serve/metrics.cpp
  serve/planner.cpp
  serve/worker_protocol.cpp
  serve/worker_process.cpp
  serve/plugin_probe.cpp
  serve/job_queue.cpp
  serve/json_codec.cpp
  serve/router.cpp
  serve/api_routes.cpp
  serve/service.cpp
  serve/store_lock.cpp
  serve/listen_socket.cpp
  serve/connection_table.cpp
  serve/deadline_stream.cpp
  serve/http_front.cpp
  serve/store_retry.cpp
  serve/retention.cpp
  slurm/command_runner.cpp
  slurm/slurm_client.cpp
  slurm/shard_scripts.cpp
  slurm/shard_tracker.cpp
  slurm/shard_set.cpp
  serve/slurm_store.cpp
  serve/slurm_executor.cpp
  serve/static_routes.cpp
  serve/plots_routes.cpp
  serve/png_writer.cpp
  serve/map_image.cpp
  serve/trace_process.cpp
  serve/trace_routes.cpp
)
target_link_libraries(mcb_server PUBLIC mcb::engine nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
                                        PkgConfig::SQLITE3 Threads::Threads ZLIB::ZLIB)
target_include_directories(mcb_server PUBLIC ${PROJECT_SOURCE_DIR}/server)
mcb_warnings(mcb_server)

add_executable(mcbench
  main.cpp
  cli_serve.cpp
  cli_worker.cpp
  cli_args.cpp
  cli_common.cpp
  cli_run.cpp
  cli_calibrate.cpp
  cli_planar_report.cpp
  cli_mrclam_report.cpp
  cli_scenarios.cpp
  cli_trace.cpp
  cli_merge.cpp
  cli_gate.cpp
  cli_filters.cpp
  cli_metrics.cpp
  cli_slurm.cpp
  cli_report.cpp
)
target_link_libraries(mcbench PRIVATE mcb_server mcb::engine nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(mcbench PRIVATE ${PROJECT_SOURCE_DIR}/server ${PROJECT_SOURCE_DIR}/engine/src)
mcb_warnings(mcbench)
set_target_properties(mcbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS mcbench RUNTIME DESTINATION bin COMPONENT runtime)
