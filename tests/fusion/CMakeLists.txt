# Sector fusion tests (proximity + Kinect → eq 8 inputs).
add_executable(fusion_test fusion_test.cpp)
target_link_libraries(fusion_test PRIVATE swarmcare::fusion swarmcare::perception GTest::gtest_main)
swarmcare_target_defaults(fusion_test)
gtest_discover_tests(fusion_test DISCOVERY_TIMEOUT 60)

# Obstacle memory (what the Kinect saw and no longer sees), also through the real perception path.
add_executable(obstacle_memory_test obstacle_memory_test.cpp)
target_link_libraries(obstacle_memory_test PRIVATE swarmcare::fusion swarmcare::perception GTest::gtest_main)
swarmcare_target_defaults(obstacle_memory_test)
gtest_discover_tests(obstacle_memory_test DISCOVERY_TIMEOUT 60)
