# Install rules. Components:
#   sdk      the plugin headers and the CMake package (find_package(mcbench)):
#            include/mcbench/estimator_plugin.h(pp), lib/cmake/mcbench/
#   runtime  the mcbench binary (bin/mcbench)
# `cmake --install BUILD --prefix P` installs both; `--component sdk` only the SDK (it needs
# nothing built).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The ABI version, read from the header so that the package reports the one it ships.
file(STRINGS ${PROJECT_SOURCE_DIR}/include/mcbench/estimator_plugin.h _mcb_abi_line
     REGEX "^#define MCB_PLUGIN_ABI_VERSION [0-9]+u?$")
string(REGEX REPLACE "^#define MCB_PLUGIN_ABI_VERSION ([0-9]+)u?$" "\\1" MCB_PLUGIN_ABI_VERSION
       "${_mcb_abi_line}")

# The plugin headers as a target, in the build tree too (mcbench::plugin, as installed).
add_library(mcb_plugin_sdk INTERFACE)
add_library(mcbench::plugin ALIAS mcb_plugin_sdk)
set_target_properties(mcb_plugin_sdk PROPERTIES EXPORT_NAME plugin)
target_include_directories(mcb_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# mcbench_add_estimator_plugin() for plugins built in this tree (tests).
include(${PROJECT_SOURCE_DIR}/cmake/mcbench_plugin.cmake)

set(MCB_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mcbench)
install(FILES ${PROJECT_SOURCE_DIR}/include/mcbench/estimator_plugin.h
              ${PROJECT_SOURCE_DIR}/include/mcbench/estimator_plugin.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mcbench COMPONENT sdk)
install(TARGETS mcb_plugin_sdk EXPORT mcbenchTargets COMPONENT sdk)
install(EXPORT mcbenchTargets NAMESPACE mcbench:: DESTINATION ${MCB_PACKAGE_DIR} COMPONENT sdk)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mcbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mcbenchConfig.cmake
                              INSTALL_DESTINATION ${MCB_PACKAGE_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the SDK (the plugin ABI has its own version check).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mcbenchConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mcbenchConfig.cmake
              ${PROJECT_BINARY_DIR}/mcbenchConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/mcbench_plugin.cmake
              ${PROJECT_SOURCE_DIR}/cmake/mcbench_plugin.map
        DESTINATION ${MCB_PACKAGE_DIR} COMPONENT sdk)
