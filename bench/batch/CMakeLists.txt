# Batch-runner speed: simulated seconds per wall second of setup h with full sensing, on one
# thread and on all cores (bench/batch/README.md).
add_executable(bench_batch bench_batch.cc)
target_link_libraries(bench_batch PRIVATE swarmcare_cli_commands CLI11::CLI11)
swarmcare_target_defaults(bench_batch)
