slamtune_add_test_folder(method DEPENDS slamtune_method FIXTURES cluster)
target_compile_definitions(test_method PRIVATE
                           SLAMTUNE_METHOD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The CLI study test drives fake_slam (built with the target tests) through slamtune.
add_dependencies(test_method fake_slam slamtune slamtune-full)
