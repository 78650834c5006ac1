# Planar mapping: simulated laser, the likelihood-field laser model, log-odds occupancy mapping,
# the grid-mapping filter type, the rbpf-slam estimator (tiled maps, scan matcher) and its type.
target_sources(mcb_planar PRIVATE
  src/robots/planar/laser_simulator.cpp
  src/robots/planar/laser_source.cpp
  src/robots/planar/likelihood_field.cpp
  src/robots/planar/log_odds_map.cpp
  src/robots/planar/mapping_trial_support.cpp
  src/robots/planar/grid_mapping_trial.cpp
  src/robots/planar/grid_mapping_point.cpp
  src/robots/planar/tiled_log_odds_map.cpp
  src/robots/planar/scan_matcher.cpp
  src/robots/planar/rbpf_slam.cpp
  src/robots/planar/rbpf_slam_trial.cpp
  src/robots/planar/rbpf_slam_point.cpp
)
