# Plain C++ mirrors of the DDS topic types in idl/swarmcare.idl (one struct per IDL type, same
# field names). Header-only, standard library only: the service cores and the in-process bus use
# these and never see DDS or the idlc-generated C structs.
add_library(swarmcare_msgs INTERFACE)
add_library(swarmcare::msgs ALIAS swarmcare_msgs)
target_include_directories(swarmcare_msgs INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(swarmcare_msgs INTERFACE cxx_std_20)
