# The multi-process launcher: child-process supervision, the plan of which nodes a setup needs,
# and running a setup as separate processes or in one process over the in-process bus.
add_library(swarmcare_launcher src/process_group.cc)
target_include_directories(swarmcare_launcher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
swarmcare_target_defaults(swarmcare_launcher)

add_library(swarmcare_run src/plan.cc src/process_run.cc src/in_process_run.cc)
target_link_libraries(swarmcare_run PUBLIC swarmcare_launcher swarmcare_simulator_core
                      swarmcare_robot_node_core swarmcare_perception_service_core
                      swarmcare_supervisor_core swarmcare::formation PRIVATE spdlog::spdlog)
target_compile_definitions(swarmcare_run PRIVATE
  SWARMCARE_SIMULATOR_EXE="$<TARGET_FILE:swarmcare-simulator>"
  SWARMCARE_ROBOT_NODE_EXE="$<TARGET_FILE:swarmcare-robot-node>"
  SWARMCARE_PERCEPTION_EXE="$<TARGET_FILE:swarmcare-perception>"
  SWARMCARE_SUPERVISOR_EXE="$<TARGET_FILE:swarmcare-supervisor>")
add_dependencies(swarmcare_run swarmcare-simulator swarmcare-robot-node swarmcare-perception
                 swarmcare-supervisor)
swarmcare_target_defaults(swarmcare_run)
