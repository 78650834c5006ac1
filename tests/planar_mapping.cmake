# Planar mapping tests: the laser, map and trajectory metrics, grid-mapping jobs.
mcb_add_test(mcb_planar_mapping_tests
  engine/robots/planar/laser_simulator_test.cpp
  engine/stats/map_metrics_test.cpp
  engine/stats/trajectory_error_test.cpp
  engine/robots/planar/grid_mapping_test.cpp
)
