# Kinect perception: depth frames → per-sector obstacle ranges and approach rates (eq 8 inputs),
# plus the recorded-input loaders (16-bit PNG, trajectory.log). No DDS.
add_library(swarmcare_perception
  src/settings.cpp
  src/rate_filter.cpp
  src/depth_processor.cpp
  src/recorded.cpp)
add_library(swarmcare::perception ALIAS swarmcare_perception)
target_include_directories(swarmcare_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_perception
  PUBLIC swarmcare::common Eigen3::Eigen opencv_core
  PRIVATE opencv_imgcodecs opencv_imgproc)
swarmcare_target_defaults(swarmcare_perception)
# The per-pixel classification loop is written to be auto-vectorised; -O2 (GCC 12) does not.
# No contraction of a·b + c into an FMA (the AVX-512 target has FMA): every kernel set then does
# the same IEEE operations and gives the same results to the bit.
set_source_files_properties(src/depth_processor.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
