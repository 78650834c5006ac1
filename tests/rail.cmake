# Rail robot tests (models, calibration, EKF, simulator).
mcb_add_test(mcb_rail_tests
  engine/io/rail_log_test.cpp
  engine/models/rail_sensor_model_test.cpp
  engine/calib/robust_fit_test.cpp
  engine/calib/delay_test.cpp
  engine/calib/smallest_adequate_test.cpp
  engine/calib/rail_motion_fit_test.cpp
  engine/filters/rail_ekf_test.cpp
  engine/spec/rail_point_test.cpp
  engine/sim/rail_accuracy_test.cpp
  LABELS unit
)
