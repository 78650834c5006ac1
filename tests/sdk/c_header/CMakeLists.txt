# A C99-only project that uses the installed SDK: proves estimator_plugin.h is plain C and that
# find_package(mcbench) and mcbench_add_estimator_plugin work without C++ enabled.
cmake_minimum_required(VERSION 3.20)
project(mcbench_c_header_test LANGUAGES C)

find_package(mcbench REQUIRED)

add_executable(c_header_test c_header_test.c)
target_link_libraries(c_header_test PRIVATE mcbench::plugin)
set_target_properties(c_header_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_header_test PRIVATE -Wall -Wextra -Wpedantic -pedantic-errors -Werror)

mcbench_add_estimator_plugin(c_plugin c_plugin.c)
set_target_properties(c_plugin PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_plugin PRIVATE -Wall -Wextra -Wpedantic -pedantic-errors -Werror)
