slamtune_add_layer(optim DEPENDS slamtune_core yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
