# The multi-process launcher: child-process supervision and the run of a scenario as separate
# processes (simulator, per robot a robot node and a perception service).
add_library(swarmcare_launcher src/process_group.cc)
target_include_directories(swarmcare_launcher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
swarmcare_target_defaults(swarmcare_launcher)
