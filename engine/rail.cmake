# Rail robot (1-D): models, calibration, EKF, simulator, and its sweep-point builder.
add_library(mcb_rail STATIC
  src/robots/rail/rail_log.cpp
  src/robots/rail/rail_models_json.cpp
  src/robots/rail/rail_sensor_model.cpp
  src/robots/rail/rail_motion_model.cpp
  src/robots/rail/calib/outlier_rules.cpp
  src/robots/rail/calib/least_squares.cpp
  src/robots/rail/calib/robust_fit.cpp
  src/robots/rail/calib/smallest_adequate.cpp
  src/robots/rail/calib/error_correlation.cpp
  src/robots/rail/calib/delay.cpp
  src/robots/rail/calib/rail_motion_fit.cpp
  src/robots/rail/calib/rail_calibration.cpp
  src/robots/rail/rail_ekf.cpp
  src/robots/rail/rail_error_states.cpp
  src/robots/rail/rail_ekf_estimator.cpp
  src/robots/rail/rail_crlb.cpp
  src/robots/rail/rail_crlb_correlated.cpp
  src/robots/rail/rail_trial.cpp
  src/robots/rail/rail_point.cpp
)
mcb_engine_component(mcb_rail)
target_link_libraries(mcb_rail PUBLIC mcb_runner mcb_estimator mcb_stats mcb_core PRIVATE nlohmann_json::nlohmann_json)
