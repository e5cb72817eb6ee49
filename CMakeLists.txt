cmake_minimum_required(VERSION 3.25)
project(eyecatch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(EYECATCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EYECATCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(EYECATCH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EYECATCH_FUZZ "Build only the libFuzzer harnesses (clang), with the sanitizers" OFF)

# Third-party libraries, all Debian 12 packages (tools/debian-packages.txt).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(OpenImageIO REQUIRED)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(cmake/EyecatchFlags.cmake)

if(EYECATCH_FUZZ)
  # The fuzz build holds only what the harnesses exercise (tests/fuzz/README.md).
  add_subdirectory(core)
  add_subdirectory(scenes)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Modules, in dependency order (DESIGN.md): each is a library target eyecatch::<name>.
add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(render)
add_subdirectory(perception)
add_subdirectory(estimator)
add_subdirectory(motor)
add_subdirectory(sim)
add_subdirectory(tools)

if(EYECATCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EYECATCH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
