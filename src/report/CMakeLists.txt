# Exports (CSV, XLSX, JSON), plots (through the plot layer) and the self-contained HTML report.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XLSXWRITER REQUIRED IMPORTED_TARGET xlsxwriter)
set(report_deps slamtune_core slamtune_method PkgConfig::XLSXWRITER fmt::fmt
                nlohmann_json::nlohmann_json)
if(TARGET slamtune_plot)
  list(APPEND report_deps slamtune_plot)
endif()
slamtune_add_layer(report DEPENDS ${report_deps})
