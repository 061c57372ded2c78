# The robot node: one process per robot (pose estimate, safety, control). Core library + main.
add_library(swarmcare_robot_node_core src/settings.cc src/obstacle_inputs.cc src/robot_node_core.cc)
target_include_directories(swarmcare_robot_node_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_robot_node_core PUBLIC swarmcare::control swarmcare::estimation
                      swarmcare::fusion swarmcare::formation swarmcare::config swarmcare::transport
                      swarmcare::services_common)
swarmcare_target_defaults(swarmcare_robot_node_core)

add_executable(swarmcare-robot-node src/main.cc)
target_link_libraries(swarmcare-robot-node PRIVATE swarmcare_robot_node_core swarmcare::service_runtime
                      swarmcare::stability)
swarmcare_target_defaults(swarmcare-robot-node)
