# Configuration: Protobuf schemas (.proto) for text-format files (.pbtxt), strict parsing, schema-
# driven validation (field_rules.proto), and conversion to the plain parameter structs of the
# math libraries.
set(_proto_dir ${CMAKE_CURRENT_SOURCE_DIR}/proto)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
# protoc is called directly: CMake 3.25's protobuf_generate mangles nested package paths.
# swarmcare_protoc(<target> <proto dir> <relative .proto files>...) adds the generated sources.
function(swarmcare_protoc target proto_dir)
  set(_srcs)
  foreach(_rel IN LISTS ARGN)
    string(REGEX REPLACE "\\.proto$" "" _stem ${_rel})
    set(_out ${_gen_dir}/${_stem}.pb.cc ${_gen_dir}/${_stem}.pb.h)
    add_custom_command(
      OUTPUT ${_out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
      COMMAND protobuf::protoc --cpp_out=${_gen_dir} -I ${proto_dir} -I ${_proto_dir}
              ${proto_dir}/${_rel}
      DEPENDS ${proto_dir}/${_rel} protobuf::protoc
      COMMENT "protoc ${_rel}" VERBATIM)
    list(APPEND _srcs ${_out})
  endforeach()
  target_sources(${target} PRIVATE ${_srcs})
  target_include_directories(${target} PUBLIC ${_gen_dir})
endfunction()

add_library(swarmcare_config_proto)
swarmcare_protoc(swarmcare_config_proto ${_proto_dir}
                 swarmcare/config/field_rules.proto swarmcare/config/robot.proto)
target_link_libraries(swarmcare_config_proto PUBLIC protobuf::libprotobuf)
swarmcare_generated_defaults(swarmcare_config_proto)
# Other units' schemas import these: expose the import path.
set(SWARMCARE_CONFIG_PROTO_DIR ${_proto_dir} CACHE INTERNAL "")

add_library(swarmcare_config src/text_config.cc src/robot_config.cc)
add_library(swarmcare::config ALIAS swarmcare_config)
target_include_directories(swarmcare_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_config PUBLIC swarmcare_config_proto swarmcare::control
                      swarmcare::stability)
target_compile_definitions(swarmcare_config PUBLIC
  SWARMCARE_DEFAULT_ROBOT_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/config/robot_default.pbtxt")
swarmcare_target_defaults(swarmcare_config)
