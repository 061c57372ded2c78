# The swarm supervisor: one (or, with a hot standby, two) per team. Core library + main.
add_library(swarmcare_supervisor_core src/settings.cc src/health.cc src/supervisor_core.cc)
target_include_directories(swarmcare_supervisor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_supervisor_core PUBLIC swarmcare::formation swarmcare::control
                      swarmcare::config swarmcare::transport swarmcare::services_common)
swarmcare_target_defaults(swarmcare_supervisor_core)

add_executable(swarmcare-supervisor src/main.cc)
target_link_libraries(swarmcare-supervisor PRIVATE swarmcare_supervisor_core swarmcare::service_runtime)
swarmcare_target_defaults(swarmcare-supervisor)
