add_executable(bench_metrics bench_metrics.cc)
target_link_libraries(bench_metrics PRIVATE swarmcare::metrics benchmark::benchmark)
swarmcare_target_defaults(bench_metrics)
