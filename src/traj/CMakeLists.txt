slamtune_add_layer(traj DEPENDS slamtune_core slamtune_plot Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
