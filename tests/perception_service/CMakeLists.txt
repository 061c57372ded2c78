add_executable(test_perception_service test_perception_service_core.cc)
target_link_libraries(test_perception_service PRIVATE swarmcare_perception_service_core swarmcare::world
                      GTest::gtest_main)
swarmcare_target_defaults(test_perception_service)
gtest_discover_tests(test_perception_service DISCOVERY_TIMEOUT 60)
