# Tests mirror the source folders; each folder with a CMakeLists.txt is one test executable.
foreach(layer IN LISTS SLAMTUNE_LAYERS ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# A real PostgreSQL server for the storage, worker and cluster tests (scripts/postgres-private.sh):
# started once before the tests that name the 'postgres' fixture, stopped after the last one.
set(SLAMTUNE_TEST_POSTGRES ${CMAKE_BINARY_DIR}/test-postgres)
add_test(NAME postgres_up COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/postgres-private.sh up
                                  ${SLAMTUNE_TEST_POSTGRES})
add_test(NAME postgres_down COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/postgres-private.sh down
                                    ${SLAMTUNE_TEST_POSTGRES})
set_tests_properties(postgres_up PROPERTIES FIXTURES_SETUP postgres)
set_tests_properties(postgres_down PROPERTIES FIXTURES_CLEANUP postgres)
