# The plant: body + motors of a two-wheeled robot (eq 1-5), kinematics, the PI closed loop of
# Appendix A.9, and a fixed-step RK4 integrator. Depends on Eigen only.
add_library(swarmcare_dynamics src/plant.cc src/pi_closed_loop.cc)
add_library(swarmcare::dynamics ALIAS swarmcare_dynamics)
target_include_directories(swarmcare_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_dynamics PUBLIC swarmcare::common Eigen3::Eigen)
swarmcare_target_defaults(swarmcare_dynamics)
