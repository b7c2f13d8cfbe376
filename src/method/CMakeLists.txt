# The thesis pipeline: default CIs, sensitivity (Spearman), selection, rates, study steps.
slamtune_add_layer(method DEPENDS slamtune_core slamtune_study slamtune_optim slamtune_target
                   slamtune_dataset fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)
