# Planar data and simulator tests (mcb_planar_data_tests).
mcb_add_test(mcb_planar_data_tests
  engine/io/planar_log_reader_test.cpp
  engine/io/occupancy_grid_test.cpp
  engine/models/camera_offset_test.cpp
  engine/models/planar_reference_cleaning_test.cpp
  engine/sim/planar_source_builder_test.cpp
  engine/sim/planar_simulator_test.cpp
)
