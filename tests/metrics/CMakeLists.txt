add_executable(test_metrics test_metrics.cc)
target_link_libraries(test_metrics PRIVATE swarmcare::metrics GTest::gtest_main)
swarmcare_target_defaults(test_metrics)
gtest_discover_tests(test_metrics DISCOVERY_TIMEOUT 60)
