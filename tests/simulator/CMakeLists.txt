# Tests of services/simulator (core library, in-process bus; one lockstep run over DDS).
# DDS domain ids 140-149 belong to this suite (see simulator_test.cpp).
add_executable(simulator_test simulator_test.cpp)
target_link_libraries(simulator_test PRIVATE swarmcare::simulator_core GTest::gtest_main)
target_compile_definitions(simulator_test PRIVATE
  SWARMCARE_TEST_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
swarmcare_target_defaults(simulator_test)
# Any participant created without an explicit config still stays on loopback.
gtest_discover_tests(simulator_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
             TIMEOUT 120)
