# The paper's controller: shape function (eq 9-10, E1), virtual torques/forces (eq 8, E2),
# reference model (eq 7), following law (E11), wheel references (eq 12), wheel PI (eq 11, E3),
# the local-minimum escape (this project's extension, switchable), and one full control step.
# Pure: no clock, no I/O, no DDS.
add_library(swarmcare_control src/shape_function.cc src/virtual_forces.cc src/reference_model.cc
            src/following_law.cc src/wheel_pi.cc src/controller.cc src/trail.cc
            src/local_minimum_escape.cc src/swept_path.cc)
add_library(swarmcare::control ALIAS swarmcare_control)
target_include_directories(swarmcare_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_control PUBLIC swarmcare::common swarmcare::dynamics)
swarmcare_target_defaults(swarmcare_control)
