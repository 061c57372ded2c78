add_executable(test_scenario test_scenario.cc)
target_link_libraries(test_scenario PRIVATE swarmcare::scenario swarmcare::testing GTest::gtest_main)
target_compile_definitions(test_scenario PRIVATE
  SWARMCARE_BROKEN_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/broken"
  SWARMCARE_PAPER_SCENARIO_DIR="${SWARMCARE_SOURCE_DIR}/deploy/scenarios/paper")
swarmcare_target_defaults(test_scenario)
gtest_discover_tests(test_scenario DISCOVERY_TIMEOUT 60)
