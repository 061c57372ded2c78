add_executable(bench_world bench_world.cc)
target_link_libraries(bench_world PRIVATE swarmcare::world benchmark::benchmark)
swarmcare_target_defaults(bench_world)
