add_executable(test_control test_shape_function.cc test_virtual_forces.cc test_reference_model.cc
               test_following_law.cc test_wheel_pi.cc test_controller.cc)
target_link_libraries(test_control PRIVATE swarmcare::control GTest::gtest_main)
swarmcare_target_defaults(test_control)
gtest_discover_tests(test_control DISCOVERY_TIMEOUT 60)
