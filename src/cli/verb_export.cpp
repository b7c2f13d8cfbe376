// slamtune export: a study's tables as CSV files, one XLSX workbook (a sheet per step) or JSON.
#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/study_commands.hpp"
#include "report/study_report.hpp"

namespace {

const slamtune::cli::VerbRegistrar reg{
    70, "export", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file, format = "csv", out, storage;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "export", "Write a study's tables as CSV, XLSX (one sheet per step) or JSON");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--format", args->format, "csv, xlsx or json")->capture_default_str();
      sub->add_option("--out", args->out, "output folder")->required();
      sub->add_option("--storage", args->storage, "storage URL (default: the file's storage:)");
      sub->callback([args, &exit_code] {
        const auto format = slamtune::report::parse_export_format(args->format);
        const auto file = slamtune::studyfile::load_study_file(args->file);
        const auto results = slamtune::method::load_study_results(file, args->storage);
        for (const auto& path : slamtune::report::export_study(results, format, args->out)) {
          std::cout << path << "\n";
        }
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
