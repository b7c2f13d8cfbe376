# The kill -9 test drives a study in a separate process (study_driver) with the stand-in target
# programs of tests/target.
add_executable(study_driver ${CMAKE_CURRENT_SOURCE_DIR}/programs/study_driver.cpp)
target_link_libraries(study_driver PRIVATE slamtune_study)
slamtune_set_warnings(study_driver)
# run_job_test writes its tiny PNGs with OpenCV (the dataset layer no longer links imgcodecs).
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
slamtune_add_test_folder(study DEPENDS slamtune_study slamtune_target slamtune_core opencv_imgcodecs
                         FIXTURES postgres)
add_dependencies(test_study study_driver fake_slam fake_stvo)
