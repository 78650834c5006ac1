# Rail robot tests (models, calibration, EKF, simulator).
