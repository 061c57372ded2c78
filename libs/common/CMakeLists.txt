# Plain value types shared by the pure libraries (geometry, sensor mounts, depth frames).
# Header-only, depends on the standard library only.
add_library(swarmcare_common INTERFACE)
add_library(swarmcare::common ALIAS swarmcare_common)
target_include_directories(swarmcare_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(swarmcare_common INTERFACE cxx_std_20)
