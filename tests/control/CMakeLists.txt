add_executable(test_control test_shape_function.cc test_virtual_forces.cc test_reference_model.cc
               test_following_law.cc test_wheel_pi.cc test_controller.cc
               test_local_minimum_escape.cc test_swept_path.cc)
# swarmcare::world: the escape's closed-loop tests ray-cast the proximity sensors in a scene.
target_link_libraries(test_control PRIVATE swarmcare::control swarmcare::world GTest::gtest_main)
swarmcare_target_defaults(test_control)
gtest_discover_tests(test_control DISCOVERY_TIMEOUT 60)
