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
# Whole-step reads of trials (train_trial_reader.cpp) parse each trial's JSON with simdjson's
# on-demand parser: 18x faster than nlohmann's DOM on the two small documents a trial has
# (0.2 s against 3.6 s per million), which a step of a million trials needs. Private: only
# that file includes it.
find_package(simdjson REQUIRED)
target_link_libraries(slamtune_method PRIVATE simdjson::simdjson)
