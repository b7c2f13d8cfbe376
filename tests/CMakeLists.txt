# Tests mirror the source folders; each folder with a CMakeLists.txt is one test executable.
foreach(layer IN LISTS SLAMTUNE_LAYERS ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
# The layering of docs/architecture.md, checked on every include under src/, and the check itself
# shown to refuse an include that runs back up.
add_test(NAME layering COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layering.sh ${CMAKE_SOURCE_DIR})
add_test(NAME layering_refuses_upward_include COMMAND bash ${CMAKE_SOURCE_DIR}/tests/layering_test.sh)
# No function under src/ longer than 150 lines (issue 33).
add_test(NAME function_lengths
         COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/function-lengths.py --fail
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# The file parsers only build typed objects once the schema has checked the file: none of their
# functions is longer than 80 lines (issue 33).
add_test(NAME parser_function_lengths
         COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/function-lengths.py --fail --limit 80
                 src/studyfile src/target/target_spec.cpp src/core/search_space_yaml.cpp
                 src/core/located_yaml.cpp src/core/yaml_schema.cpp src/optim/factory.cpp
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# Every parser's fuzz harness, replayed over its corpus in every build (tests/fuzz/README.md).
add_subdirectory(fuzz)
# The Python package's pytest suite (tests/python), one ctest.
if(SLAMTUNE_PYTHON)
  add_subdirectory(python)
endif()

# A real PostgreSQL server for the storage, worker and cluster tests (scripts/postgres-private.sh):
# started once before the tests that name the 'postgres' fixture, stopped after the last one.
set(SLAMTUNE_TEST_POSTGRES ${CMAKE_BINARY_DIR}/test-postgres)
add_test(NAME postgres_up COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/postgres-private.sh up
                                  ${SLAMTUNE_TEST_POSTGRES})
add_test(NAME postgres_down COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/postgres-private.sh down
                                    ${SLAMTUNE_TEST_POSTGRES})
set_tests_properties(postgres_up PROPERTIES FIXTURES_SETUP "postgres;cluster")
set_tests_properties(postgres_down PROPERTIES FIXTURES_CLEANUP "postgres;cluster")

# A one-node Slurm cluster of this machine (scripts/slurm-single-node.sh, root only) for the
# cluster tests; the tests bring it up themselves too (idempotent), the cleanup stops it.
# The 'cluster' fixture is both servers (one name: gtest_discover_tests cannot pass a list).
set(SLAMTUNE_TEST_SLURM ${CMAKE_BINARY_DIR}/test-slurm)
add_test(NAME slurm_up COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/slurm-single-node.sh up
                               ${SLAMTUNE_TEST_SLURM})
add_test(NAME slurm_down COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/slurm-single-node.sh down
                                 ${SLAMTUNE_TEST_SLURM})
set_tests_properties(slurm_up PROPERTIES FIXTURES_SETUP cluster)
set_tests_properties(slurm_down PROPERTIES FIXTURES_CLEANUP cluster)
