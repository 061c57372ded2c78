# Perception tests: analytic frames and the real depth data (shared/data/real-depth).
add_executable(perception_test perception_test.cpp)
target_link_libraries(perception_test PRIVATE swarmcare::perception opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(perception_test PRIVATE
  SWARMCARE_REAL_DEPTH_DIR="${SWARMCARE_SHARED_DIR}/data/real-depth")
swarmcare_target_defaults(perception_test)
gtest_discover_tests(perception_test DISCOVERY_TIMEOUT 60)
