# Planar data: readers, reference cleaning, camera offset, simulator, scenario source builder.
target_sources(mcb_planar PRIVATE
  src/io/planar_log_reader.cpp
  src/io/beacon_map_reader.cpp
  src/io/occupancy_grid.cpp
  src/models/reference_cleaning.cpp
  src/models/camera_offset.cpp
  src/models/grid_alignment.cpp
  src/models/odometry_increment.cpp
  src/models/planar_noise_fit.cpp
  src/sim/planar_simulator.cpp
  src/sim/planar_sources.cpp
  src/spec/planar_source_builder.cpp
)
