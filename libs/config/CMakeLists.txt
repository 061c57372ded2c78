# Configuration: Protobuf schemas (.proto) for text-format files (.pbtxt), strict parsing, schema-
# driven validation (field_rules.proto), and conversion to the plain parameter structs of the
# math libraries.
set(_proto_dir ${CMAKE_CURRENT_SOURCE_DIR}/proto)
add_library(swarmcare_config_proto)
swarmcare_protoc(swarmcare_config_proto ${_proto_dir}
                 swarmcare/config/field_rules.proto swarmcare/config/robot.proto
                 swarmcare/config/robot_node.proto swarmcare/config/perception_service.proto
                 swarmcare/config/supervisor.proto)
target_link_libraries(swarmcare_config_proto PUBLIC protobuf::libprotobuf)
swarmcare_generated_defaults(swarmcare_config_proto)

add_library(swarmcare_config src/text_config.cc src/robot_config.cc)
add_library(swarmcare::config ALIAS swarmcare_config)
target_include_directories(swarmcare_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_config PUBLIC swarmcare_config_proto swarmcare::control
                      swarmcare::stability)
target_compile_definitions(swarmcare_config PUBLIC
  SWARMCARE_DEFAULT_ROBOT_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/config/robot_default.pbtxt")
swarmcare_target_defaults(swarmcare_config)
