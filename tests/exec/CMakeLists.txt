# The kill -9 test drives a study in a separate process (study_driver) with the stand-in target
# programs of tests/target.
add_executable(study_driver ${CMAKE_CURRENT_SOURCE_DIR}/programs/study_driver.cpp)
target_link_libraries(study_driver PRIVATE slamtune_exec)
slamtune_set_warnings(study_driver)
# run_job_test writes its tiny PNGs with OpenCV (the dataset layer no longer links imgcodecs).
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
# The cluster test needs both servers: the 'cluster' fixture (PostgreSQL and one-node Slurm).
slamtune_add_test_folder(exec DEPENDS slamtune_exec slamtune_storage slamtune_target slamtune_core
                         opencv_imgcodecs FIXTURES cluster)
add_dependencies(test_exec study_driver fake_slam fake_stvo slamtune slamtune-full)
