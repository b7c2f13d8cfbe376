# The documented commands as a user types them: the slamtune, stvo and fake_slam programs of
# this build, driven through a shell (tests skip when they have not been built).
slamtune_add_test_folder(cli)
add_dependencies(test_cli slamtune slamtune-full stvo fake_slam)
