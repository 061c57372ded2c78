# Reports: text tables, JSON (nlohmann-json), CSV time series, trajectory PNGs and the
# Figure-10-style panel (OpenCV drawing). Pure library apart from writing the files it is asked to.
add_library(swarmcare_report src/tables.cc src/json_csv.cc src/plot.cc)
add_library(swarmcare::report ALIAS swarmcare_report)
target_include_directories(swarmcare_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_report
  PUBLIC swarmcare::metrics swarmcare::world nlohmann_json::nlohmann_json opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
swarmcare_target_defaults(swarmcare_report)
