# Perception tests: analytic frames and the real depth data (shared/data/real-depth), and
# rendered scenes from swarmcare::world (a separate executable: perception itself does not
# depend on world).
add_executable(perception_test perception_test.cpp)
target_link_libraries(perception_test PRIVATE swarmcare::perception opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(perception_test PRIVATE
  SWARMCARE_REAL_DEPTH_DIR="${SWARMCARE_SHARED_DIR}/data/real-depth")
swarmcare_target_defaults(perception_test)
gtest_discover_tests(perception_test DISCOVERY_TIMEOUT 60)

add_executable(perception_scene_test perception_scene_test.cpp)
target_link_libraries(perception_scene_test PRIVATE
  swarmcare::perception swarmcare::fusion swarmcare::world GTest::gtest_main)
swarmcare_target_defaults(perception_scene_test)
gtest_discover_tests(perception_scene_test DISCOVERY_TIMEOUT 60)
