# Rail robot (1-D): models, calibration, EKF, simulator, and its sweep-point builder.
add_library(mcb_rail STATIC
  src/spec/rail_point.cpp
)
mcb_engine_component(mcb_rail)
target_link_libraries(mcb_rail PUBLIC mcb_core PRIVATE nlohmann_json::nlohmann_json)
