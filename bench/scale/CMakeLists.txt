# Scale run: 8 teams x 2 robots in real time as processes (swarmcare run's launcher) with a
# monitoring participant: missed 100 Hz deadlines and CPU per process (DDS domain 171).
# Not a ctest test (60+ s, loads the machine). Run: build/bench/scale/bench_scale [--duration 60]
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE swarmcare_run swarmcare::transport CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bench_scale PRIVATE
  SWARMCARE_BENCH_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
swarmcare_target_defaults(bench_scale)
