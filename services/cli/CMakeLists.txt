# `swarmcare`: the project's command-line tool. Subcommands: stability (section 3.3 check of a
# robot configuration), run (a scenario as separate processes or in one process), batch (N seeds of a
# scenario or family in-process on all cores), paper (the paper's eight setups, the
# main job). The library holds the command logic so tests and
# bench/batch can call it directly.
add_library(swarmcare_cli_commands src/stability_command.cc src/run_command.cc src/batch_command.cc
            src/paper_command.cc)
target_include_directories(swarmcare_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(swarmcare_cli_commands PUBLIC swarmcare::config swarmcare::stability
                      swarmcare_run swarmcare::report swarmcare::service_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
swarmcare_target_defaults(swarmcare_cli_commands)

add_executable(swarmcare src/main.cc)
target_link_libraries(swarmcare PRIVATE swarmcare_cli_commands)
swarmcare_target_defaults(swarmcare)
