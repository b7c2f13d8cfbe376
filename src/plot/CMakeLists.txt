find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
slamtune_add_layer(plot DEPENDS slamtune_core PkgConfig::CAIRO fmt::fmt)
