cmake_minimum_required(VERSION 3.25)
project(mcbench VERSION 0.1.0 LANGUAGES CXX)

option(MCB_BUILD_TESTS "Build GoogleTest tests" ON)
option(MCB_BUILD_BENCH "Build Google Benchmark micro-benchmarks" ON)
option(MCB_WERROR "Treat warnings as errors (CI)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(Threads REQUIRED)

include(cmake/mcb_helpers.cmake)
include(cmake/sanitizers.cmake)

execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MCB_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT MCB_GIT_REVISION)
  set(MCB_GIT_REVISION "unknown")
endif()

add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(web web-cmake)  # its pages go to ${PROJECT_BINARY_DIR}/web, beside mcbench
include(cmake/install.cmake)
if(MCB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MCB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
include(cmake/cold_build.cmake)  # MCB_PCH, MCB_UNITY: after every target exists
