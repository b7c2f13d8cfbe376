# The thesis pipeline: default CIs, sensitivity (Spearman), selection, rates, study steps.
slamtune_add_layer(method DEPENDS slamtune_core slamtune_study slamtune_optim slamtune_target
                   slamtune_dataset fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)
# The importance analysis (fANOVA) needs a random regression forest whose trees can be read
# back: OpenCV's ml module (cv::ml::RTrees, DTrees::getNodes/getSplits), a Debian package of a
# library the project links already (dataset uses OpenCV's core), instead of a forest written
# here. Private: no method header includes OpenCV; headers as SYSTEM (they warn under C++20).
find_package(OpenCV 4 REQUIRED COMPONENTS core ml)
add_library(slamtune_opencv_ml INTERFACE)
target_include_directories(slamtune_opencv_ml SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(slamtune_opencv_ml INTERFACE opencv_ml opencv_core)
target_link_libraries(slamtune_method PRIVATE slamtune_opencv_ml)
