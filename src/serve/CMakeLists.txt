# `slamtune serve`: the live dashboard over HTTP (cpp-httplib, Debian's libcpp-httplib-dev,
# built with OpenSSL/zlib/brotli support: its pkg-config flags must be used as they are, they
# change the classes' layout). Reads storage read-only; pages reuse the report's sections.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
slamtune_add_layer(serve DEPENDS slamtune_report slamtune_method slamtune_storage slamtune_plot
                   slamtune_core PkgConfig::HTTPLIB Threads::Threads fmt::fmt
                   nlohmann_json::nlohmann_json)
