# Proximity + Kinect sector fusion: the d_i, ḋ_i of eq 8 with per-source staleness limits, and the
# obstacle memory (what the Kinect saw and no longer sees).
# Uses only perception's value types and its rate filter; no DDS, no I/O.
add_library(swarmcare_fusion src/sector_fusion.cpp src/obstacle_memory.cpp)
add_library(swarmcare::fusion ALIAS swarmcare_fusion)
target_include_directories(swarmcare_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_fusion PUBLIC swarmcare::common swarmcare::perception)
swarmcare_target_defaults(swarmcare_fusion)
