add_executable(test_robot_node test_robot_node_core.cc)
# swarmcare::world: a test ray-casts the proximity sensors at the rehabilitee.
target_link_libraries(test_robot_node PRIVATE swarmcare_robot_node_core swarmcare::dynamics swarmcare::world
                      GTest::gtest_main)
swarmcare_target_defaults(test_robot_node)
gtest_discover_tests(test_robot_node DISCOVERY_TIMEOUT 60)
