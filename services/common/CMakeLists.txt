# What every service shares: the lockstep protocol (header-only, no DDS) and the runtime plumbing
# of a service's main: common command-line options, logging, signals, the DDS bus.
add_library(swarmcare_services_common INTERFACE)
add_library(swarmcare::services_common ALIAS swarmcare_services_common)
target_include_directories(swarmcare_services_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_services_common INTERFACE swarmcare::transport)
target_compile_features(swarmcare_services_common INTERFACE cxx_std_20)

add_library(swarmcare_service_runtime src/runtime.cc)
add_library(swarmcare::service_runtime ALIAS swarmcare_service_runtime)
target_link_libraries(swarmcare_service_runtime PUBLIC swarmcare::services_common swarmcare::transport
                      swarmcare::config spdlog::spdlog CLI11::CLI11)
swarmcare_target_defaults(swarmcare_service_runtime)
