add_executable(test_report test_report.cc)
target_link_libraries(test_report PRIVATE swarmcare::report swarmcare::scenario opencv_imgcodecs
                      GTest::gtest_main)
swarmcare_target_defaults(test_report)
gtest_discover_tests(test_report DISCOVERY_TIMEOUT 60)
