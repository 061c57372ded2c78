# The transport layer: idlc-generated topic types (swarmcare_idl), the Bus interface with its two
# implementations (InProcessBus without DDS, DdsBus over the Cyclone DDS 0.10 C API), the topic/QoS
# table and Cyclone configuration selection. The only library that includes dds/ headers.

# ---- swarmcare_idl: C types and topic descriptors from idl/swarmcare.idl (never committed) ----
idlc_generate(TARGET swarmcare_idl_generated
              FILES ${SWARMCARE_SOURCE_DIR}/idl/swarmcare.idl
              DEFAULT_EXTENSIBILITY final)
# idlc_generate makes an INTERFACE library whose sources would be compiled into every consumer;
# one static library holds them once instead.
add_library(swarmcare_idl STATIC)
add_library(swarmcare::idl ALIAS swarmcare_idl)
target_link_libraries(swarmcare_idl PRIVATE swarmcare_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(swarmcare_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(swarmcare_idl PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)
swarmcare_generated_defaults(swarmcare_idl)

# ---- swarmcare_transport ----
add_library(swarmcare_transport STATIC
  src/bus.cpp
  src/in_process_bus.cpp
  src/cyclone_config.cpp
  src/entity.cpp
  src/dds_conversions.cpp
  src/dds_bus.cpp)
add_library(swarmcare::transport ALIAS swarmcare_transport)
target_include_directories(swarmcare_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarmcare_transport
  PUBLIC swarmcare::msgs CycloneDDS::ddsc Threads::Threads
  PRIVATE swarmcare::idl)
# The shipped loopback configuration, found when no install tree has one (cyclone_config.h).
target_compile_definitions(swarmcare_transport PRIVATE
  SWARMCARE_TRANSPORT_DEFAULT_CONFIG="${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
swarmcare_target_defaults(swarmcare_transport)

install(FILES ${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/loopback.xml
              ${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/lan-multicast.xml
              ${SWARMCARE_SOURCE_DIR}/deploy/cyclonedds/lan-unicast.xml
        DESTINATION share/swarmcare/cyclonedds)
