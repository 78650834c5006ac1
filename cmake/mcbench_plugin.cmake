# mcbench_add_estimator_plugin(NAME SOURCES...)
#
# Builds an estimator plugin: a MODULE library named NAME.so (no "lib" prefix; NAME.dylib on
# macOS) in the current binary directory, which is what `mcbench --plugin-dir DIR` loads.
# Position-independent, compiled as C++17 or later, linked against mcbench::plugin, with hidden
# symbol visibility so that only the entry point (MCB_PLUGIN_ENTRY: mcbench_plugin_init) is
# exported; on ELF platforms a linker version script enforces that and --no-undefined makes a
# missing symbol a link error rather than a dlopen failure. Sources may be C or C++.
set(_MCBENCH_PLUGIN_VERSION_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/mcbench_plugin.map")

function(mcbench_add_estimator_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "mcbench_add_estimator_plugin(${name}): no sources")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE mcbench::plugin)
  get_property(_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if("CXX" IN_LIST _languages)
    target_compile_features(${name} PRIVATE cxx_std_17)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux" OR CMAKE_SYSTEM_NAME MATCHES "BSD")
    target_link_options(${name} PRIVATE "LINKER:--version-script=${_MCBENCH_PLUGIN_VERSION_SCRIPT}"
                                        "LINKER:--no-undefined")
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS "${_MCBENCH_PLUGIN_VERSION_SCRIPT}")
  endif()
endfunction()
