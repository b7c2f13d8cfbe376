# Stereo sequences on disk: KITTI odometry and KITTI raw layouts, calibration, frame ranges.
# OpenCV is used only to decode images; its headers come in as SYSTEM (they warn under C++20).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
if(NOT TARGET slamtune_opencv)
  add_library(slamtune_opencv INTERFACE)
  target_include_directories(slamtune_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(slamtune_opencv INTERFACE opencv_core opencv_imgcodecs)
endif()
slamtune_add_layer(dataset DEPENDS slamtune_core slamtune_opencv)
