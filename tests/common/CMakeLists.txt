# Test helpers shared by several suites (header-only).
add_library(swarmcare_testing INTERFACE)
add_library(swarmcare::testing ALIAS swarmcare_testing)
target_include_directories(swarmcare_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_testing INTERFACE swarmcare::config GTest::gtest)
