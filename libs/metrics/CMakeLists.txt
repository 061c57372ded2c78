# Per-run metrics from ground-truth recordings (following error, clearances, collisions and their
# cause, ripple, modes, protective-stop reaction, formation health) and pass/fail. Pure library.
add_library(swarmcare_metrics src/metrics.cc src/batch.cc)
add_library(swarmcare::metrics ALIAS swarmcare_metrics)
target_include_directories(swarmcare_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_metrics PUBLIC swarmcare::common swarmcare::world)
swarmcare_target_defaults(swarmcare_metrics)
