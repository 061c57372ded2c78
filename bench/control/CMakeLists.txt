add_executable(bench_control bench_control.cc)
target_link_libraries(bench_control PRIVATE swarmcare::control swarmcare::dynamics benchmark::benchmark)
swarmcare_target_defaults(bench_control)
