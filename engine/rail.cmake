# Rail robot (1-D): models, calibration, EKF, simulator, and its sweep-point builder.
add_library(mcb_rail STATIC
  src/io/rail_log.cpp
  src/io/rail_models_json.cpp
  src/models/rail_sensor_model.cpp
  src/models/rail_motion_model.cpp
  src/calib/outlier_rules.cpp
  src/calib/least_squares.cpp
  src/calib/robust_fit.cpp
  src/calib/smallest_adequate.cpp
  src/calib/delay.cpp
  src/calib/rail_motion_fit.cpp
  src/calib/rail_calibration.cpp
  src/filters/rail_ekf.cpp
  src/filters/rail_ekf_estimator.cpp
  src/sim/rail_trial.cpp
  src/spec/rail_point.cpp
)
mcb_engine_component(mcb_rail)
target_link_libraries(mcb_rail PUBLIC mcb_core PRIVATE nlohmann_json::nlohmann_json)
