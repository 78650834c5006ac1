# The plugin SDK as a user gets it: install the sdk component, build the examples and a C99
# project from the prefix alone, check their exports and run them in a stand-in host
# (tests/sdk/sdk_test.cmake). Needs nothing built.
add_test(NAME mcb_sdk_install_and_examples
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sdk_test -DNM=${CMAKE_NM}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DWERROR=${MCB_WERROR} -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/sdk_test.cmake)
set_tests_properties(mcb_sdk_install_and_examples PROPERTIES LABELS e2e TIMEOUT 600)
