# Planar robot (2-D): logs, beacon map, simulator (planar_data.cmake) and particle filter, EKF,
# sweep-point builder (planar_filters.cmake), in one component library.
add_library(mcb_planar STATIC)
mcb_engine_component(mcb_planar)
target_link_libraries(mcb_planar PUBLIC mcb_runner mcb_estimator mcb_stats mcb_core
                                 PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
include(planar_data.cmake)
include(planar_filters.cmake)
include(planar_mapping.cmake)
