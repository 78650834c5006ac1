# Rail robot tests (models, calibration, EKF, simulator).
mcb_add_test(mcb_rail_tests
  engine/sim/rail_accuracy_test.cpp
  LABELS e2e
)
