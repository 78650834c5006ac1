# Planar data: readers, reference cleaning, camera offset, simulator, scenario source builder.
target_sources(mcb_planar PRIVATE
  src/robots/planar/planar_log_reader.cpp
  src/robots/planar/beacon_map_reader.cpp
  src/robots/planar/occupancy_grid.cpp
  src/robots/planar/occupancy_grid_reader.cpp
  src/robots/planar/reference_cleaning.cpp
  src/robots/planar/reference_scatter.cpp
  src/robots/planar/camera_offset.cpp
  src/robots/planar/grid_alignment.cpp
  src/robots/planar/grid_alignment_cache.cpp
  src/robots/planar/odometry_increment.cpp
  src/robots/planar/planar_noise_fit.cpp
  src/robots/planar/planar_simulator.cpp
  src/robots/planar/planar_crlb.cpp
  src/robots/planar/planar_sources.cpp
  src/robots/planar/planar_source_builder.cpp
  src/robots/planar/mrclam_reader.cpp
  src/robots/planar/mrclam_run.cpp
  src/robots/planar/mrclam_noise_fit.cpp
  src/robots/planar/mrclam_simulator.cpp
  src/robots/planar/mrclam_source_builder.cpp
)
