# The tests read and write images with OpenCV (an independent codec checks ours).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d)
slamtune_add_test_folder(synth DEPENDS slamtune_synth slamtune_traj opencv_core opencv_imgcodecs
                         opencv_features2d opencv_imgproc)
# The low-light CLI test runs `slamtune synth` of this build.
add_dependencies(test_synth slamtune slamtune-full)
