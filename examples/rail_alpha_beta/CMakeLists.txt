# An mcbench estimator plugin built against the installed SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<mcbench install prefix> && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(rail_alpha_beta LANGUAGES CXX)

find_package(mcbench 0.1 REQUIRED)

mcbench_add_estimator_plugin(rail_alpha_beta rail_alpha_beta.cpp)
target_compile_options(rail_alpha_beta PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast)
