# Planar filter tests (mcb_planar_filter_tests).
