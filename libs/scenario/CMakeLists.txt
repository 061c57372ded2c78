# Scenario files: Protobuf schema (proto/swarmcare/scenario/scenario.proto), loader with field
# rules and semantic validation, conversion to the world library's types, randomized families,
# and the paper's eight setups (deploy/scenarios/paper) compiled in. Pure library: no DDS.
set(_proto_dir ${CMAKE_CURRENT_SOURCE_DIR}/proto)
add_library(swarmcare_scenario_proto)
swarmcare_protoc(swarmcare_scenario_proto ${_proto_dir} swarmcare/scenario/scenario.proto)
target_link_libraries(swarmcare_scenario_proto PUBLIC swarmcare_config_proto protobuf::libprotobuf)
swarmcare_generated_defaults(swarmcare_scenario_proto)

# The shipped setups as string constants (re-generated when a file changes).
set(_paper_dir ${SWARMCARE_SOURCE_DIR}/deploy/scenarios/paper)
file(GLOB _paper_files CONFIGURE_DEPENDS ${_paper_dir}/*.pbtxt)
list(SORT _paper_files)
set(SWARMCARE_PAPER_ENTRIES "")
foreach(_file IN LISTS _paper_files)
  file(READ ${_file} _text)
  get_filename_component(_name ${_file} NAME)
  string(APPEND SWARMCARE_PAPER_ENTRIES "    {\"${_name}\", R\"swarmcare_pbtxt(${_text})swarmcare_pbtxt\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_paper_files})
set(SWARMCARE_PAPER_DIR ${_paper_dir})
configure_file(src/built_in_texts.cc.in ${CMAKE_CURRENT_BINARY_DIR}/built_in_texts.cc @ONLY)

add_library(swarmcare_scenario
  src/scenario.cc
  src/simulation_setup.cc
  src/family.cc
  ${CMAKE_CURRENT_BINARY_DIR}/built_in_texts.cc)
add_library(swarmcare::scenario ALIAS swarmcare_scenario)
target_include_directories(swarmcare_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(swarmcare_scenario PUBLIC swarmcare_scenario_proto swarmcare::config
                      swarmcare::world swarmcare::metrics PRIVATE swarmcare::control)
swarmcare_target_defaults(swarmcare_scenario)
