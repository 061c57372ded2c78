# bench_perception: Kinect perception per 640×480 frame vs a plain copy of the frame (issue 3).
add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE swarmcare::perception opencv_core opencv_imgproc benchmark::benchmark)
target_compile_definitions(bench_perception PRIVATE
  SWARMCARE_REAL_DEPTH_DIR="${SWARMCARE_SHARED_DIR}/data/real-depth")
swarmcare_target_defaults(bench_perception)
