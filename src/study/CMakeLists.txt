# Studies, trials and runs: Storage (SQLite first), the parallel Executor, repeat statistics.
find_package(SQLite3 REQUIRED)
slamtune_add_layer(study DEPENDS slamtune_target slamtune_dataset slamtune_traj slamtune_core
                   SQLite::SQLite3 Threads::Threads fmt::fmt)
