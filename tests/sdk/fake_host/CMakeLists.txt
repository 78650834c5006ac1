# A stand-in host for the SDK test: loads the example plugins with dlopen through the C ABI
# only and runs them on small synthetic runs (the real host is mcbench --plugin-dir).
cmake_minimum_required(VERSION 3.20)
project(mcbench_fake_host LANGUAGES CXX)

find_package(mcbench REQUIRED)

add_executable(fake_host fake_host.cpp)
target_link_libraries(fake_host PRIVATE mcbench::plugin ${CMAKE_DL_LIBS})
target_compile_features(fake_host PRIVATE cxx_std_17)
target_compile_options(fake_host PRIVATE -Wall -Wextra -Wpedantic -Werror)
