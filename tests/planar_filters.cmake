# Planar filter tests (mcb_planar_filter_tests): unit tests, and the recorded-run targets
# (mcb_planar_filter_recorded_tests, label statistical).
mcb_add_test(mcb_planar_filter_tests
  engine/robots/planar/planar_motion_model_test.cpp
  engine/robots/planar/simd_kernels_test.cpp
  engine/robots/planar/ziggurat_test.cpp
  engine/robots/planar/resample_test.cpp
  engine/robots/planar/sighting_correlation_test.cpp
  engine/robots/planar/correlation_state_test.cpp
  engine/robots/planar/particle_filter_kalman_test.cpp
  engine/robots/planar/particle_filter_estimate_test.cpp
  engine/robots/planar/particle_filter_allocation_test.cpp
  engine/robots/planar/particle_filter_blocks_test.cpp
  engine/robots/planar/particle_lineage_test.cpp
  engine/robots/planar/tempering_test.cpp
  engine/robots/planar/planar_consistency_test.cpp
  engine/robots/planar/planar_trial_test.cpp
  engine/robots/planar/planar_point_test.cpp
  engine/robots/planar/planar_odometry_consistency_test.cpp
)
mcb_add_test(mcb_planar_filter_recorded_tests
  engine/robots/planar/planar_filter_recorded_test.cpp
  LABELS statistical
)
mcb_add_test(mcb_planar_crlb_efficiency_tests
  engine/robots/planar/planar_crlb_efficiency_test.cpp
  LABELS statistical
)
