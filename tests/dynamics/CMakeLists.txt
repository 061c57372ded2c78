add_executable(test_dynamics test_plant.cc test_pi_closed_loop.cc)
target_link_libraries(test_dynamics PRIVATE swarmcare::dynamics swarmcare::control GTest::gtest_main)
swarmcare_target_defaults(test_dynamics)
gtest_discover_tests(test_dynamics DISCOVERY_TIMEOUT 60)
