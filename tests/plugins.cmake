# Plugin host tests (tests/engine/plugin/) and the small test plugins they load (tests/plugins/),
# each a MODULE library in its own directory ${MCB_TEST_PLUGIN_DIR}/<name>/<name>.so so that a
# test (or `--plugin-dir`) can point at exactly one of them. segv_at_step, throws, nan_cov,
# endless and huge_alloc are also what the service tests use to check job isolation.
enable_language(C)
set(MCB_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/test_plugins)

function(mcb_add_test_plugin name source)
  add_library(${name} MODULE ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include
                                             ${CMAKE_CURRENT_SOURCE_DIR}/plugins)
  set_target_properties(${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        C_STANDARD 99 C_EXTENSIONS OFF
                        C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${MCB_TEST_PLUGIN_DIR}/${name})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  if(MCB_WERROR)
    target_compile_options(${name} PRIVATE -Werror)
  endif()
endfunction()

set(MCB_TEST_PLUGINS good no_entry abi_mismatch init_error bad_params duplicate_type
                     segv_at_step nan_cov endless huge_alloc throws slow_step crash_at_load
                     hang_at_load)
foreach(plugin IN LISTS MCB_TEST_PLUGINS)
  if(plugin STREQUAL "throws")
    mcb_add_test_plugin(${plugin} plugins/${plugin}.cpp)
  else()
    mcb_add_test_plugin(${plugin} plugins/${plugin}.c)
  endif()
endforeach()
add_custom_target(mcb_test_plugins DEPENDS ${MCB_TEST_PLUGINS})

mcb_add_test(mcb_plugin_tests
  engine/plugin/estimator_definition_test.cpp
  engine/plugin/plugin_library_test.cpp
  engine/plugin/plugin_factories_test.cpp
  engine/plugin/plugin_laser_test.cpp
)
target_compile_definitions(mcb_plugin_tests PRIVATE MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}")
add_dependencies(mcb_plugin_tests mcb_test_plugins)

# The two example plugins built in-tree with the SDK's own function, into one directory, for
# the CLI and service tests (tests/cli/plugin_cli_test.cpp, tests/server/plugin_service_test.cpp).
# mcb_sdk_install_and_examples builds the same sources from an installed SDK, as a user does.
set(MCB_EXAMPLE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/example_plugins)
foreach(example planar_ukf rail_alpha_beta)
  mcbench_add_estimator_plugin(example_${example}
                               ${PROJECT_SOURCE_DIR}/examples/${example}/${example}.cpp)
  set_target_properties(example_${example} PROPERTIES OUTPUT_NAME ${example}
                        LIBRARY_OUTPUT_DIRECTORY ${MCB_EXAMPLE_PLUGIN_DIR})
  mcb_warnings(example_${example})
endforeach()
add_custom_target(mcb_example_plugins DEPENDS example_planar_ukf example_rail_alpha_beta)

mcb_add_test(mcb_plugin_cli_tests
  cli/plugin_cli_test.cpp
  LABELS e2e
)
target_compile_definitions(mcb_plugin_cli_tests PRIVATE
                           MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}"
                           MCB_EXAMPLE_PLUGIN_DIR="${MCB_EXAMPLE_PLUGIN_DIR}")
add_dependencies(mcb_plugin_cli_tests mcbench mcb_test_plugins mcb_example_plugins)
