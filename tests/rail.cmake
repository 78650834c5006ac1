# Rail robot tests (models, calibration, EKF, simulator).
mcb_add_test(mcb_rail_tests
  engine/robots/rail/rail_log_test.cpp
  engine/robots/rail/rail_sensor_model_test.cpp
  engine/robots/rail/calib/robust_fit_test.cpp
  engine/robots/rail/calib/delay_test.cpp
  engine/robots/rail/calib/smallest_adequate_test.cpp
  engine/robots/rail/calib/error_correlation_test.cpp
  engine/robots/rail/calib/rail_motion_fit_test.cpp
  engine/robots/rail/rail_ekf_test.cpp
  engine/robots/rail/rail_ekf_consistency_test.cpp
  engine/robots/rail/rail_error_states_test.cpp
  engine/robots/rail/rail_point_test.cpp
  engine/robots/rail/rail_accuracy_test.cpp
  engine/robots/rail/rail_crlb_test.cpp
  LABELS unit
)
