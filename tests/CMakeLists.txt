# Tests mirror the source folders; each folder with a CMakeLists.txt is one test executable.
foreach(layer IN LISTS SLAMTUNE_LAYERS ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
