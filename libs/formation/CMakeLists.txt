# Formation geometry and the supervisor's leader policy: pure math, no DDS (services/supervisor
# wires it to topics).
add_library(swarmcare_formation src/slots.cc src/leader_policy.cc src/filing.cc)
add_library(swarmcare::formation ALIAS swarmcare_formation)
target_include_directories(swarmcare_formation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_formation PUBLIC swarmcare::common)
swarmcare_target_defaults(swarmcare_formation)
