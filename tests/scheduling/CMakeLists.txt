# Real-time scheduling by role (issue 4, scale): the services' --realtime-priority, --nice, --cpus
# (services/common runtime.h) and the priorities the launcher gives each child (launcher/run.h).
# No timing is measured here (bench/scale does that). DDS domain 172.
add_executable(test_scheduling test_scheduling.cc)
target_link_libraries(test_scheduling PRIVATE swarmcare_run swarmcare::service_runtime spdlog::spdlog
                      Threads::Threads GTest::gtest_main)
target_compile_definitions(test_scheduling PRIVATE
  SWARMCARE_LOOPBACK_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
swarmcare_target_defaults(test_scheduling)
gtest_discover_tests(test_scheduling DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
