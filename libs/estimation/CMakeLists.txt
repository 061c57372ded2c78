# The robot's own pose estimate: an extended Kalman filter fusing wheel odometry (eq 3) with RFID
# floor-tag position fixes; the person tracker (a constant-velocity Kalman filter on her tag) and
# the centred average that smooths her trail for the leader's slot. Depends on Eigen only.
add_library(swarmcare_estimation src/pose_filter.cc src/target_tracker.cc src/centred_average.cc)
add_library(swarmcare::estimation ALIAS swarmcare_estimation)
target_include_directories(swarmcare_estimation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_estimation PUBLIC swarmcare::common Eigen3::Eigen)
swarmcare_target_defaults(swarmcare_estimation)
