slamtune_add_test_folder(serve DEPENDS slamtune_serve)
# The browser test drives a study through the slamtune executables with fake_slam as target.
add_dependencies(test_serve fake_slam slamtune slamtune-full)
