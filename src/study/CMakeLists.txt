find_package(SQLite3 REQUIRED)
slamtune_add_layer(study DEPENDS slamtune_target slamtune_core SQLite::SQLite3 Threads::Threads)
