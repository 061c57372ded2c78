# The world simulator service: swarmcare_simulator_core (the world, the lockstep and real-time
# loops over a transport::Bus, ground-truth recording, the command line) and the short main
# `swarmcare-simulator`. The batch runner and tests/simulator link the core.
add_library(swarmcare_simulator_core
  src/setup.cc
  src/simulated_world.cc
  src/ground_truth.cc
  src/simulator.cc
  src/from_scenario.cc
  src/evaluation.cc
  src/app.cc)
add_library(swarmcare::simulator_core ALIAS swarmcare_simulator_core)
target_include_directories(swarmcare_simulator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_simulator_core
  PUBLIC swarmcare::world swarmcare::dynamics swarmcare::config swarmcare::transport
         swarmcare::scenario swarmcare::metrics swarmcare::services_common
  PRIVATE swarmcare::service_runtime swarmcare::report spdlog::spdlog CLI11::CLI11
          nlohmann_json::nlohmann_json)
swarmcare_target_defaults(swarmcare_simulator_core)

add_executable(swarmcare-simulator src/main.cc)
target_link_libraries(swarmcare-simulator PRIVATE swarmcare_simulator_core)
swarmcare_target_defaults(swarmcare-simulator)
install(TARGETS swarmcare-simulator RUNTIME DESTINATION bin)
