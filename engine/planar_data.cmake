# Planar data: readers, reference cleaning, camera offset, simulator, scenario source builder.
target_sources(mcb_planar PRIVATE
  src/io/planar_log_reader.cpp
  src/io/beacon_map_reader.cpp
  src/io/occupancy_grid.cpp
  src/models/reference_cleaning.cpp
)
