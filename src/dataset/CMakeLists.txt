# Stereo sequences on disk: KITTI odometry, KITTI raw and ASL (EuRoC / TUM-VI) layouts, calibration, frame ranges, and
# the image files themselves (image_file.hpp). Images are decoded and written with libpng and
# libjpeg directly, not OpenCV's imgcodecs: that one links ~140 shared libraries (GDAL, GDCM,
# OpenEXR...) whose loading dominated the start-up of every program linking this layer.
# OpenCV's core remains for the cv::Mat of load_stereo_images; its headers come in as SYSTEM
# (they warn under C++20).
# calib3d and imgproc rectify the distorted images of ASL sequences (stereoRectify, remap).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # fast PNG inflate
if(NOT TARGET slamtune_opencv)
  add_library(slamtune_opencv INTERFACE)
  target_include_directories(slamtune_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(slamtune_opencv INTERFACE opencv_core opencv_imgproc opencv_calib3d)
endif()
slamtune_add_layer(dataset DEPENDS slamtune_core slamtune_opencv)
target_link_libraries(slamtune_dataset PRIVATE PNG::PNG JPEG::JPEG PkgConfig::LIBDEFLATE)
