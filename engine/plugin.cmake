# Plugin host (DESIGN.md, "Your own estimator (plugins)"): loads estimator plugins built against
# the C ABI in include/mcbench/estimator_plugin.h and adapts their estimators to the engine's
# estimator interfaces.
add_library(mcb_plugin STATIC
  src/plugin/host_api.cpp
  src/plugin/estimator_definition.cpp
  src/plugin/plugin_library.cpp
  src/plugin/plugin_planar_estimator.cpp
  src/plugin/plugin_rail_estimator.cpp
)
mcb_engine_component(mcb_plugin)
target_include_directories(mcb_plugin PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(mcb_plugin PUBLIC mcb_rail mcb_planar mcb_runner mcb_estimator mcb_core PRIVATE ${CMAKE_DL_LIBS})
