# The Python package's pytest suite, one ctest: Debian's interpreter with the package from the
# build tree (build/python), the programs of build/bin for the comparisons with the CLI, and
# ../shared for evo's reference data (its tests skip when it is absent); the 'postgres' fixture
# for the PostgreSQL study test (tests/CMakeLists.txt).
add_test(NAME python_pytest
         COMMAND ${SLAMTUNE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(
  python_pytest
  PROPERTIES TIMEOUT 900
             FIXTURES_REQUIRED postgres
             ENVIRONMENT
             "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SLAMTUNE_BIN=${CMAKE_BINARY_DIR}/bin;SLAMTUNE_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared;PYTHONDONTWRITEBYTECODE=1;SLAMTUNE_TEST_POSTGRES=${CMAKE_BINARY_DIR}/test-postgres")
