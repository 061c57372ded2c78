# The robot's own pose estimate: an extended Kalman filter fusing wheel odometry (eq 3) with RFID
# floor-tag position fixes. Depends on Eigen only.
add_library(swarmcare_estimation src/pose_filter.cc src/target_tracker.cc)
add_library(swarmcare::estimation ALIAS swarmcare_estimation)
target_include_directories(swarmcare_estimation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_estimation PUBLIC swarmcare::common Eigen3::Eigen)
swarmcare_target_defaults(swarmcare_estimation)
