# The tests write their images with OpenCV (an independent codec checks the dataset's reader).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
slamtune_add_test_folder(dataset DEPENDS slamtune_dataset opencv_imgcodecs)
