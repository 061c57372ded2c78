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

# Protobuf schemas: swarmcare_protoc(<target> <proto dir> <.proto paths relative to it>...) runs
# protoc directly (CMake 3.25's protobuf_generate mangles nested package paths), adds the
# generated sources to <target> and its output folder to the include path. Every schema may import
# swarmcare/config/field_rules.proto (validation rules) and the other config schemas.
set(SWARMCARE_CONFIG_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/libs/config/proto)
function(swarmcare_protoc target proto_dir)
  set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
  set(_srcs)
  foreach(_rel IN LISTS ARGN)
    string(REGEX REPLACE "\\.proto$" "" _stem ${_rel})
    set(_out ${_gen_dir}/${_stem}.pb.cc ${_gen_dir}/${_stem}.pb.h)
    add_custom_command(
      OUTPUT ${_out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
      COMMAND protobuf::protoc --cpp_out=${_gen_dir} -I ${proto_dir} -I ${SWARMCARE_CONFIG_PROTO_DIR}
              ${proto_dir}/${_rel}
      DEPENDS ${proto_dir}/${_rel} protobuf::protoc
      COMMENT "protoc ${_rel}" VERBATIM)
    list(APPEND _srcs ${_out})
  endforeach()
  target_sources(${target} PRIVATE ${_srcs})
  target_include_directories(${target} PUBLIC ${_gen_dir})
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
