#pragma once
// `slamtune report`: one self-contained HTML page with every table and figure of a study, plus
// the figures as SVG and PNG files beside it; and `slamtune export` in CSV, XLSX or JSON.

#include <filesystem>
#include <string>

#include "method/study_results.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::report {

struct ReportOptions {
  std::size_t max_rows_in_page = 40;  // long tables (training trials) are cut in the page
  bool trajectories = true;           // top views of default and best candidate per sequence
};

// Writes OUT/index.html (self-contained) and OUT/figures/*.{svg,png}. Returns the page's path.
std::filesystem::path write_study_report(const studyfile::StudyFile& file,
                                         const method::StudyResults& results,
                                         const std::filesystem::path& out,
                                         const ReportOptions& options = {});

enum class ExportFormat { csv, xlsx, json };
ExportFormat parse_export_format(const std::string& text);  // InputError naming --format
// CSV: OUT/<table>.csv each; XLSX: OUT/<study>.xlsx; JSON: OUT/<study>.json. Returns the paths.
std::vector<std::string> export_study(const method::StudyResults& results, ExportFormat format,
                                      const std::filesystem::path& out);

}  // namespace slamtune::report
