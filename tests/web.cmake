# Dashboard tests (label e2e), run by `node --test` with the packages of web/node_modules:
# two browser tests (Debian chromium, headless, via playwright-core) against a real
# `mcbench serve`, and a render test (Vega's Node API, and the report in Chromium).
# Screenshots go to ${PROJECT_BINARY_DIR}/web-screenshots/.
find_program(MCB_NODE node REQUIRED)
foreach(t browser_views browser_controls render)
  add_test(NAME web_${t}
           COMMAND ${MCB_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/web/${t}.test.mjs)
  set_tests_properties(web_${t} PROPERTIES LABELS e2e TIMEOUT 600
                       ENVIRONMENT "MCB_BINARY_DIR=${PROJECT_BINARY_DIR};MCB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
