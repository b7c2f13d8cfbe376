# Every bench/*.cpp is one program that prints figures (no assertions, no timing in tests).
# Each links every layer present and reads its arguments with CLI11; see bench/README.md.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${SLAMTUNE_SOURCE_ROOT})
  target_link_libraries(${name} PRIVATE CLI11::CLI11)  # arguments and --help (bench_cli.hpp)
  foreach(layer IN LISTS SLAMTUNE_LAYERS)
    if(TARGET slamtune_${layer})
      target_link_libraries(${name} PRIVATE slamtune_${layer})
    endif()
  endforeach()
  target_compile_definitions(${name} PRIVATE SLAMTUNE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
                                             SLAMTUNE_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                             SLAMTUNE_SOURCE_ROOT_DIR="${CMAKE_SOURCE_DIR}")
  slamtune_set_warnings(${name})
endforeach()
