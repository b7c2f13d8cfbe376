# One place for the warning policy: every target of the project calls slamtune_set_warnings().
function(slamtune_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # GCC 12's -Wrestrict reports std::string appends inside libstdc++ (char_traits.h:431,
  # "accessing 9223372036854775810 or more bytes") that cannot overlap: GCC bug 105651, fixed
  # in GCC 13. It fires once -O3 code is also -fPIC (the Python module's layers), on code that
  # was clean before, so it is off for GCC 12 only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(SLAMTUNE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A library of one layer: all .cpp files of its folder, include root src/, warnings on.
function(slamtune_add_layer name)
  # FIXTURES: ctest fixtures the folder's tests need (e.g. "postgres", a server started once).
  cmake_parse_arguments(ARG "" "" "DEPENDS;FIXTURES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  # Each NAME.schema.json of the folder (a JSON Schema, docs/usage/study-file.md) is compiled in
  # as slamtune::embedded::NAME_schema_json, a std::string_view, so the programs need no file.
  file(GLOB schemas CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.schema.json)
  foreach(schema IN LISTS schemas)
    get_filename_component(schema_file ${schema} NAME)
    string(REPLACE ".schema.json" "" schema_name ${schema_file})
    # file(READ) alone would not make an edited schema reconfigure: say that it must.
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema})
    file(READ ${schema} SLAMTUNE_EMBEDDED_TEXT)
    set(SLAMTUNE_EMBEDDED_NAME ${schema_name}_schema_json)
    configure_file(${PROJECT_SOURCE_DIR}/cmake/embedded_text.cpp.in
                   ${CMAKE_CURRENT_BINARY_DIR}/${schema_name}_schema_json.cpp @ONLY)
    list(APPEND sources ${CMAKE_CURRENT_BINARY_DIR}/${schema_name}_schema_json.cpp)
  endforeach()
  add_library(slamtune_${name} STATIC ${sources})
  target_include_directories(slamtune_${name} PUBLIC ${SLAMTUNE_SOURCE_ROOT})
  target_link_libraries(slamtune_${name} PUBLIC ${ARG_DEPENDS})
  slamtune_set_warnings(slamtune_${name})
endfunction()

# A GoogleTest executable of one test folder: all .cpp files, discovered by ctest.
function(slamtune_add_test_folder name)
  # FIXTURES: ctest fixtures the folder's tests need (e.g. "postgres", a server started once).
  cmake_parse_arguments(ARG "" "" "DEPENDS;FIXTURES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(
    test_${name} PRIVATE SLAMTUNE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
                         SLAMTUNE_BINARY_DIR="${CMAKE_BINARY_DIR}"
                         SLAMTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  slamtune_set_warnings(test_${name})
  set(properties TIMEOUT 600)
  if(ARG_FIXTURES)
    list(APPEND properties FIXTURES_REQUIRED "${ARG_FIXTURES}")
  endif()
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()
