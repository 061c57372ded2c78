add_executable(test_config test_robot_config.cc)
target_link_libraries(test_config PRIVATE swarmcare::config swarmcare::testing GTest::gtest_main)
target_compile_definitions(test_config PRIVATE
  SWARMCARE_BROKEN_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/broken")
swarmcare_target_defaults(test_config)
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)
