# The thesis pipeline: default CIs, sensitivity (Spearman), selection, rates, study steps.
slamtune_add_layer(method DEPENDS slamtune_core slamtune_study slamtune_optim fmt::fmt
                   nlohmann_json::nlohmann_json yaml-cpp)
