# A program built on an installed eyecatch: cmake -S examples/consumer -B B -DCMAKE_PREFIX_PATH=P
cmake_minimum_required(VERSION 3.25)
project(eyecatch_consumer LANGUAGES CXX)

find_package(eyecatch 0.1 REQUIRED)

add_executable(catch_default main.cc)
# The targets bring the include path, C++20, the Eigen ABI definitions and the dependencies.
target_link_libraries(catch_default PRIVATE eyecatch::sim)
