# Studies, trials and runs: Storage (SQLite, PostgreSQL through libpqxx), the parallel Executor,
# repeat statistics.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
slamtune_add_layer(study DEPENDS slamtune_target slamtune_dataset slamtune_traj slamtune_core
                   SQLite::SQLite3 PkgConfig::PQXX Threads::Threads fmt::fmt)
