# Tests of libs/transport (and of the IDL and Cyclone configurations it ships).
# DDS domain ids 100-129 belong to this suite (see transport_test.cpp).
add_executable(transport_test_peer transport_test_peer.cpp)
target_link_libraries(transport_test_peer PRIVATE swarmcare::transport)
swarmcare_target_defaults(transport_test_peer)

add_executable(transport_test transport_test.cpp)
target_link_libraries(transport_test PRIVATE swarmcare::transport swarmcare::idl GTest::gtest_main)
add_dependencies(transport_test transport_test_peer)
target_compile_definitions(transport_test PRIVATE
  SWARMCARE_TEST_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
  SWARMCARE_TEST_CONFIG_DIR="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds"
  SWARMCARE_TEST_IDL_FILE="${SWARMCARE_SOURCE_DIR}/idl/swarmcare.idl"
  SWARMCARE_TEST_TOPICS_MD="${SWARMCARE_SOURCE_DIR}/libs/transport/TOPICS.md"
  SWARMCARE_TEST_PEER="$<TARGET_FILE:transport_test_peer>")
swarmcare_target_defaults(transport_test)
# Any participant created without an explicit config (raw C calls) still stays on loopback.
gtest_discover_tests(transport_test DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml"
             TIMEOUT 120)
