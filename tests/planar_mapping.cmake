# Planar mapping tests: the laser, map and trajectory metrics, grid-mapping jobs.
mcb_add_test(mcb_planar_mapping_tests
  engine/robots/planar/laser_simulator_test.cpp
  engine/robots/planar/likelihood_field_test.cpp
  engine/robots/planar/laser_localisation_test.cpp
  engine/robots/planar/log_odds_map_test.cpp
  engine/stats/map_metrics_test.cpp
  engine/stats/trajectory_error_test.cpp
  engine/robots/planar/grid_mapping_test.cpp
  engine/robots/planar/rbpf_slam_test.cpp
)
# The lab-mapping scenario through the service and the CLI (the mcbench binary runs the jobs).
mcb_add_test(mcb_mapping_service_tests
  server/mapping_service_test.cpp
  LIBS mcb_server_test_support nlohmann_json::nlohmann_json
  LABELS e2e
)
add_dependencies(mcb_mapping_service_tests mcbench)
