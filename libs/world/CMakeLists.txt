# The simulated world: 2.5-D scene geometry, ray casts, contacts, moving people, sensor models and
# the Kinect depth renderer. Pure library: no DDS, no I/O. Depends on swarmcare::common only
# (Eigen is allowed here but not needed).
add_library(swarmcare_world
  src/geometry.cc
  src/scene.cc
  src/contacts.cc
  src/depth_renderer.cc
  src/pedestrians.cc
  src/sensors.cc
  src/example_scenes.cc
)
add_library(swarmcare::world ALIAS swarmcare_world)
target_include_directories(swarmcare_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_world PUBLIC swarmcare::common)
swarmcare_target_defaults(swarmcare_world)
# The renderer's AVX-512 kernels are compiled for a target that has FMA; no contraction of a·b + c
# into one FMA, so that every kernel set does the same IEEE operations and renders the same frames.
set_source_files_properties(src/depth_renderer.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
