# The perception service: one process per robot's Kinect (depth frames → obstacle scans).
add_library(swarmcare_perception_service_core src/perception_service_core.cc src/settings.cc)
target_include_directories(swarmcare_perception_service_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_perception_service_core PUBLIC swarmcare::perception swarmcare::dynamics
                      swarmcare::config swarmcare::transport swarmcare::services_common)
swarmcare_target_defaults(swarmcare_perception_service_core)

add_executable(swarmcare-perception src/main.cc)
target_link_libraries(swarmcare-perception PRIVATE swarmcare_perception_service_core swarmcare::service_runtime)
swarmcare_target_defaults(swarmcare-perception)
