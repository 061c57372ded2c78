# swarmcare: middleware for service-robot teams that escort a walking person.
# Layout: libs/ (pure math + transport), services/ (one executable each), idl/ (DDS topic types),
# tests/ (GoogleTest via ctest), bench/ (Google Benchmark), deploy/ (install, run, Cyclone configs).
cmake_minimum_required(VERSION 3.25)
project(swarmcare VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SWARMCARE_BUILD_TESTS "Build the test suite" ON)
option(SWARMCARE_BUILD_BENCH "Build the benchmarks" ON)

# Every dependency is a Debian 12 package (deploy/install-deps.sh); none is vendored.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Threads REQUIRED)

# Per-target settings: C++20 and warnings as errors on our own code only (never global flags).
function(swarmcare_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion -Werror)
endfunction()

# Generated code (protobuf, idlc) gets the same standard but not our warning set.
function(swarmcare_generated_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# Paths the code needs at run time (shipped configs, shared data for tests).
set(SWARMCARE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(SWARMCARE_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared CACHE PATH
    "The project's shared/ folder (paper, real depth data)")

add_subdirectory(libs)
add_subdirectory(services)

if(SWARMCARE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(SWARMCARE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
