# Planar filters: particle filter, motion and sensor models, resampling, EKF, point builder.
target_sources(mcb_planar PRIVATE
  src/filters/simd_dispatch.cpp
  src/filters/fast_math.cpp
  src/filters/ziggurat.cpp
  src/filters/resample.cpp
  src/filters/planar_motion_model.cpp
  src/filters/beacon_sensor_model.cpp
  src/filters/kld_sampling.cpp
  src/filters/recovery.cpp
  src/filters/particle_filter.cpp
  src/filters/planar_ekf.cpp
  src/filters/planar_pf_estimator.cpp
  src/filters/planar_ekf_estimator.cpp
  src/filters/planar_trial.cpp
  src/spec/planar_point.cpp
)
