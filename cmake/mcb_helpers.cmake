# Warnings for every mcbench target; errors too when MCB_WERROR is on (CI).
function(mcb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  # GCC 12 reports -Wrestrict inside std::string's operator+ at -O2 (a false positive,
  # GCC bug 105329), and, where its inlining differs (a precompiled header is enough:
  # `"/" + std::to_string(i)` in json_locate.cpp and param_table.cpp), -Wstringop-overflow and
  # -Warray-bounds in the same libstdc++ code ("specified bound between 9223372036854775810 and
  # 18446744073709551615", "pointer overflow between offset [2, 9223372036854775807]"). None is
  # about our code, so the three are off for GCC 12 only; clang's builds (scripts/ci-hardening.sh)
  # keep their own -Warray-bounds, and ASan checks every access at run time.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overflow -Wno-array-bounds)
  endif()
  if(MCB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# mcb_add_test(name source... [LABELS l...]): one GoogleTest executable linked against the
# engine, discovered test by test. Tests find the data root and the checkout through the
# environment set here, exactly as a user's shell would.
function(mcb_add_test name)
  cmake_parse_arguments(ARG "" "" "LABELS;LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE mcb::engine GTest::gtest_main GTest::gmock ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/engine/src)
  target_compile_definitions(${name} PRIVATE MCB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MCB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  mcb_warnings(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()
