add_executable(test_cli test_stability_command.cc)
target_link_libraries(test_cli PRIVATE swarmcare_cli_commands GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE
  SWARMCARE_CLI_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SWARMCARE_BROKEN_CONFIG_DIR="${SWARMCARE_SOURCE_DIR}/tests/config/broken"
  SWARMCARE_CLI_BINARY="$<TARGET_FILE:swarmcare>")
add_dependencies(test_cli swarmcare)
swarmcare_target_defaults(test_cli)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
