# MRCLAM tests (mcb_planar_mrclam_tests): the reader on synthetic files, and the source, filters,
# simulator and determinism on the real dataset 6 (about 20 s in all on 2 cores, Release).
mcb_add_test(mcb_planar_mrclam_tests
  engine/robots/planar/mrclam_reader_test.cpp
  engine/robots/planar/mrclam_source_test.cpp
)
# Every robot of dataset 6 with both built-in filters (label statistical; about 25 s).
mcb_add_test(mcb_planar_mrclam_targets_tests
  engine/robots/planar/mrclam_targets_test.cpp
  LABELS statistical
)
