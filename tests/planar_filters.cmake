# Planar filter tests (mcb_planar_filter_tests): unit tests, and the recorded-run targets
# (mcb_planar_filter_recorded_tests, label statistical).
mcb_add_test(mcb_planar_filter_tests
  engine/filters/planar_motion_model_test.cpp
  engine/filters/simd_kernels_test.cpp
  engine/filters/ziggurat_test.cpp
  engine/filters/resample_test.cpp
  engine/filters/particle_filter_kalman_test.cpp
  engine/filters/particle_filter_estimate_test.cpp
  engine/filters/planar_trial_test.cpp
  engine/spec/planar_point_test.cpp
)
mcb_add_test(mcb_planar_filter_recorded_tests
  engine/filters/planar_filter_recorded_test.cpp
  LABELS statistical
)
