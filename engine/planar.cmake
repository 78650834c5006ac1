# Planar robot (2-D): logs, beacon map, particle filter, EKF, simulator, sweep-point builder.
add_library(mcb_planar STATIC
  src/spec/planar_point.cpp
)
mcb_engine_component(mcb_planar)
target_link_libraries(mcb_planar PUBLIC mcb_core PRIVATE nlohmann_json::nlohmann_json)
