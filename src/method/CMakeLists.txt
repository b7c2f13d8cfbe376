# The thesis pipeline's steps over storage: default CIs, sensitivity, train, select, the
# validation race, test, rates, and the recommendation.
slamtune_add_layer(method DEPENDS slamtune_exec slamtune_studyfile slamtune_analysis slamtune_storage
                   slamtune_optim slamtune_target slamtune_dataset slamtune_core fmt::fmt
                   nlohmann_json::nlohmann_json yaml-cpp)
# Whole-step reads of trials (train_trial_reader.cpp) parse each trial's JSON with simdjson's
# on-demand parser: 18x faster than nlohmann's DOM on the two small documents a trial has
# (0.2 s against 3.6 s per million), which a step of a million trials needs. Private: only
# that file includes it.
find_package(simdjson REQUIRED)
target_link_libraries(slamtune_method PRIVATE simdjson::simdjson)
