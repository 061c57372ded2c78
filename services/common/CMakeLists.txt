# What every service shares: the lockstep protocol, start-up plumbing (logging, signals, the
# Cyclone configuration choice). Header-only parts need no DDS; the rest links transport.
add_library(swarmcare_services_common INTERFACE)
add_library(swarmcare::services_common ALIAS swarmcare_services_common)
target_include_directories(swarmcare_services_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(swarmcare_services_common INTERFACE cxx_std_20)
