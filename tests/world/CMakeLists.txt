add_executable(world_test world_test.cc)
target_link_libraries(world_test PRIVATE swarmcare::world GTest::gtest_main)
swarmcare_target_defaults(world_test)
gtest_discover_tests(world_test DISCOVERY_TIMEOUT 60)
