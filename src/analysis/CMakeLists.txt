# Analyses of a table of trials: Spearman sensitivity, importance with interactions (fANOVA
# over a random forest) and the ablation path's statistics.
slamtune_add_layer(analysis DEPENDS slamtune_core fmt::fmt)
# The importance analysis (fANOVA) needs a random regression forest whose trees can be read
# back: OpenCV's ml module (cv::ml::RTrees, DTrees::getNodes/getSplits), a Debian package of a
# library the project links already (dataset uses OpenCV's core), instead of a forest written
# here. Private: no analysis header includes OpenCV; headers as SYSTEM (they warn under C++20).
find_package(OpenCV 4 REQUIRED COMPONENTS core ml)
add_library(slamtune_opencv_ml INTERFACE)
target_include_directories(slamtune_opencv_ml SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(slamtune_opencv_ml INTERFACE opencv_ml opencv_core)
target_link_libraries(slamtune_analysis PRIVATE slamtune_opencv_ml)
