# Planar robot tests (logs, particle filter, EKF, simulator).
