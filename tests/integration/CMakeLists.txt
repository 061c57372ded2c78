# Multi-process tests: real simulator, robot node and perception processes over DDS on loopback.
# DDS domain ids 150-169 belong to this suite (one per test, so tests never cross-talk).
add_executable(test_integration test_multiprocess.cc test_supervisor_failover.cc)
target_link_libraries(test_integration PRIVATE swarmcare_run swarmcare::transport swarmcare::testing GTest::gtest_main)
target_compile_definitions(test_integration PRIVATE
  SWARMCARE_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
  SWARMCARE_SCENARIO_DIR="${SWARMCARE_SOURCE_DIR}/deploy/scenarios/paper"
  SWARMCARE_UNSTABLE_ROBOT_CONFIG="${SWARMCARE_SOURCE_DIR}/tests/cli/data/errata_example_cphi1.pbtxt")
swarmcare_target_defaults(test_integration)
gtest_discover_tests(test_integration DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
             TIMEOUT 300 RUN_SERIAL TRUE)
