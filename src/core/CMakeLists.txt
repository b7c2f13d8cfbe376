slamtune_add_layer(core DEPENDS Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json Boost::boost)
