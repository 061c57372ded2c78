# Control-loop latency benchmark: encoders -> real swarmcare-robot-node control step -> wheel
# command, against a raw Cyclone ping-pong of the same samples in the same run (DDS domain 170).
# Not a ctest test. Run: build/bench/latency/bench_latency [--round-trips N] [--rounds R]
add_executable(bench_latency bench_latency.cpp)
target_link_libraries(bench_latency PRIVATE swarmcare::transport swarmcare::idl swarmcare::msgs
                      swarmcare_launcher CLI11::CLI11)
target_compile_definitions(bench_latency PRIVATE
  SWARMCARE_BENCH_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
  SWARMCARE_BENCH_ROBOT_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/config/robot_default.pbtxt"
  SWARMCARE_BENCH_ROBOT_NODE_EXE="$<TARGET_FILE:swarmcare-robot-node>")
add_dependencies(bench_latency swarmcare-robot-node)
swarmcare_target_defaults(bench_latency)
