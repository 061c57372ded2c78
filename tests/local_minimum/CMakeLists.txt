# Setups d and e (a low table across the path) in-process with the law as printed and with the
# local-minimum escape (libs/control local_minimum_escape.h).
add_executable(test_local_minimum test_local_minimum.cc)
target_link_libraries(test_local_minimum PRIVATE swarmcare_run swarmcare_scenario swarmcare_metrics
                      swarmcare::config swarmcare::testing GTest::gtest_main)
swarmcare_target_defaults(test_local_minimum)
gtest_discover_tests(test_local_minimum DISCOVERY_TIMEOUT 60)
