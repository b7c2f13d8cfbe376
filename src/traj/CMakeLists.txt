slamtune_add_layer(traj DEPENDS slamtune_core Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
