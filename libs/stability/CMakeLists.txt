# Section 3.3 of the paper, corrected (E4-E8), as an engineering check: closed-form and numeric
# linearisation of the reference model near walls, eigenvalues (Eigen) and Routh-Hurwitz.
add_library(swarmcare_stability src/wall_model.cc src/analysis.cc)
add_library(swarmcare::stability ALIAS swarmcare_stability)
target_include_directories(swarmcare_stability PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_stability PUBLIC swarmcare::control Eigen3::Eigen)
swarmcare_target_defaults(swarmcare_stability)
