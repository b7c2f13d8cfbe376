# Studies, trials and runs kept in storage: the Storage interface, SQLite, PostgreSQL through
# libpqxx, the copy between storages, and reads of a step's trials in parallel parts.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
# libpq itself: its URL parser splits a password off the URL (postgres_password.cpp).
pkg_check_modules(PQ REQUIRED IMPORTED_TARGET libpq)
slamtune_add_layer(storage DEPENDS slamtune_target slamtune_core SQLite::SQLite3 PkgConfig::PQXX
                   PkgConfig::PQ Threads::Threads fmt::fmt)
