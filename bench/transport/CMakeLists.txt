# Transport benchmarks: raw Cyclone ping-pong baseline vs the DdsBus layer (DDS domain 130).
add_executable(bench_transport bench_transport.cpp)
target_link_libraries(bench_transport PRIVATE swarmcare::transport swarmcare::idl benchmark::benchmark)
target_compile_definitions(bench_transport PRIVATE
  SWARMCARE_BENCH_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
swarmcare_target_defaults(bench_transport)
