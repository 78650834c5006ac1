# Planar data and simulator tests (mcb_planar_data_tests).
