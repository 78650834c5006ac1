# Planar filters: particle filter, motion and sensor models, resampling, EKF, point builder.
target_sources(mcb_planar PRIVATE
  src/robots/planar/fast_math.cpp
  src/robots/planar/resample.cpp
  src/robots/planar/planar_motion_model.cpp
  src/robots/planar/beacon_sensor_model.cpp
  src/robots/planar/sighting_correlation.cpp
  src/robots/planar/landmark_error_state.cpp
  src/robots/planar/camera_range_state.cpp
  src/robots/planar/kld_sampling.cpp
  src/robots/planar/recovery.cpp
  src/robots/planar/particle_lineage.cpp
  src/robots/planar/tempering.cpp
  src/robots/planar/particle_filter.cpp
  src/robots/planar/planar_ekf.cpp
  src/robots/planar/planar_pf_estimator.cpp
  src/robots/planar/planar_ekf_estimator.cpp
  src/robots/planar/planar_trial.cpp
  src/robots/planar/planar_point.cpp
)
