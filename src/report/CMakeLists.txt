# Exports (CSV, XLSX, JSON), plots (through the plot layer) and the self-contained HTML report.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XLSXWRITER REQUIRED IMPORTED_TARGET xlsxwriter)
slamtune_add_layer(report DEPENDS slamtune_core slamtune_method slamtune_plot slamtune_traj
                   slamtune_dataset PkgConfig::XLSXWRITER fmt::fmt nlohmann_json::nlohmann_json)
