# The slamtune executable: main.cpp plus one file per verb, linked against every layer present.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cli/version.hpp @ONLY)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(slamtune ${cli_sources})
target_include_directories(slamtune PRIVATE ${SLAMTUNE_SOURCE_ROOT}
                                            ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(slamtune PRIVATE CLI11::CLI11 fmt::fmt)
foreach(layer IN LISTS SLAMTUNE_LAYERS)
  if(TARGET slamtune_${layer})
    target_link_libraries(slamtune PRIVATE slamtune_${layer})
  endif()
endforeach()
slamtune_set_warnings(slamtune)
