# Tests of the run evaluation (simulator::EvaluateTeam) and the batch runner (`swarmcare batch`),
# all in-process (no DDS). Suites are prefixed with Batch (ctest -R ^Batch).
add_executable(test_batch test_evaluation.cc test_batch_command.cc)
target_link_libraries(test_batch PRIVATE swarmcare_cli_commands GTest::gtest_main)
swarmcare_target_defaults(test_batch)
gtest_discover_tests(test_batch DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
