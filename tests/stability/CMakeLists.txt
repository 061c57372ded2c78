add_executable(test_stability test_wall_model.cc test_analysis.cc test_corridor_convergence.cc)
target_link_libraries(test_stability PRIVATE swarmcare::stability swarmcare::config
                      swarmcare::dynamics GTest::gtest_main)
swarmcare_target_defaults(test_stability)
gtest_discover_tests(test_stability DISCOVERY_TIMEOUT 60)
