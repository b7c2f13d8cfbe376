# stvo: the embedded stereo SLAM (library + the `stvo` program in app/).
# OpenCV and Ceres headers come in as SYSTEM: they raise warnings under C++20.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d)
find_package(Ceres 2 REQUIRED)
add_library(slamtune_vo_thirdparty INTERFACE)
target_include_directories(slamtune_vo_thirdparty SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
get_target_property(ceres_includes Ceres::ceres INTERFACE_INCLUDE_DIRECTORIES)
if(ceres_includes)
  target_include_directories(slamtune_vo_thirdparty SYSTEM INTERFACE ${ceres_includes})
endif()
target_link_libraries(slamtune_vo_thirdparty INTERFACE opencv_core opencv_imgproc
                                                       opencv_features2d opencv_calib3d Ceres::ceres)
set_target_properties(Ceres::ceres PROPERTIES SYSTEM TRUE)

slamtune_add_layer(vo DEPENDS slamtune_core slamtune_dataset slamtune_traj slamtune_vo_thirdparty
                   yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
add_subdirectory(app)
