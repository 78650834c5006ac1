# Planar data and simulator tests (mcb_planar_data_tests).
mcb_add_test(mcb_planar_data_tests
  engine/robots/planar/planar_log_reader_test.cpp
  engine/robots/planar/occupancy_grid_test.cpp
  engine/robots/planar/grid_alignment_cache_test.cpp
  engine/robots/planar/camera_offset_test.cpp
  engine/robots/planar/planar_reference_cleaning_test.cpp
  engine/robots/planar/planar_reference_scatter_test.cpp
  engine/robots/planar/planar_source_builder_test.cpp
  engine/robots/planar/planar_simulator_test.cpp
  engine/robots/planar/planar_crlb_test.cpp
)
