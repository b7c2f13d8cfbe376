# Running SLAM systems as black boxes: process control, settings writers, adapters, scoring.
slamtune_add_layer(target DEPENDS slamtune_traj slamtune_dataset slamtune_core yaml-cpp)
