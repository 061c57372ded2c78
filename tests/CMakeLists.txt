# Each subfolder with a CMakeLists.txt is one unit; target references resolve at generate time,
# so the order of inclusion does not matter.
file(GLOB _units LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _units)
foreach(_unit IN LISTS _units)
  # SWARMCARE_SKIP_UNITS (a ;-list) leaves units out, e.g. while one is half-written.
  if(_unit IN_LIST SWARMCARE_SKIP_UNITS)
    continue()
  endif()
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_unit} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_unit}/CMakeLists.txt)
    add_subdirectory(${_unit})
  endif()
endforeach()
