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
                     segv_at_step nan_cov endless huge_alloc throws)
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
)
target_compile_definitions(mcb_plugin_tests PRIVATE MCB_TEST_PLUGIN_DIR="${MCB_TEST_PLUGIN_DIR}")
add_dependencies(mcb_plugin_tests mcb_test_plugins)
