# Planar robot tests: data/simulator (planar_data.cmake) and filters (planar_filters.cmake).
include(planar_data.cmake)
include(planar_filters.cmake)
include(planar_mrclam.cmake)
include(planar_mapping.cmake)
