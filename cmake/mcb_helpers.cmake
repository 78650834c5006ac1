# Warnings for every mcbench target; errors too when MCB_WERROR is on (CI).
function(mcb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  # GCC 12 reports -Wrestrict inside std::string's operator+ at -O2 (a false positive,
  # GCC bug 105329), and -Wstringop-overflow in the same place ("specified bound between
  # 9223372036854775809 and 18446744073709551615" for a short string's insert, where inlining
  # differs: with precompiled headers in json_locate.cpp, in a unity build in the MRCLAM files);
  # neither is about our code, so both are off for GCC 12 only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overflow)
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
