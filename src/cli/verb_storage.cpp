// slamtune storage copy FROM TO: moves studies between storages (SQLite <-> PostgreSQL).
#include <fmt/format.h>

#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "storage/storage.hpp"
#include "storage/storage_copy.hpp"

namespace {

struct CopyArgs {
  std::string from;
  std::string to;
  std::string study;
};

const slamtune::cli::VerbRegistrar reg{
    49, "storage", [](CLI::App& app, int& exit_code) {
      auto args = std::make_shared<CopyArgs>();
      auto* storage = app.add_subcommand("storage", "Work on a storage as a whole");
      storage->require_subcommand(1);
      auto* copy = storage->add_subcommand(
          "copy",
          "Copy studies (trials, runs, results, step state) to another storage, e.g. "
          "sqlite:study.db to postgresql://USER@HOST:PORT/DB, to continue them there");
      copy->add_option("from", args->from, "source storage URL")->required();
      copy->add_option("to", args->to, "destination storage URL")->required();
      copy->add_option("--study", args->study, "only this study (default: all)");
      copy->callback([args, &exit_code] {
        // The source is only read: a mistyped sqlite: path is an error, not a new empty file.
        auto from = slamtune::storage::open_storage_read_only(args->from);
        const auto only =
            args->study.empty() ? std::nullopt : std::optional<std::string>(args->study);
        // Checked before the destination exists: `--study nope` leaves no empty file behind.
        slamtune::storage::studies_to_copy(*from, only);
        auto to = slamtune::storage::open_storage(args->to);
        const auto report = slamtune::storage::copy_studies(*from, *to, only);
        std::string names;
        for (const auto& name : report.studies) names += (names.empty() ? "" : ", ") + name;
        std::cout << fmt::format(
            "copied {} stud{} ({}) from {} to {}: {} trials, {} runs{}\n", report.studies.size(),
            report.studies.size() == 1 ? "y" : "ies", names.empty() ? "none" : names, from->url(),
            to->url(), report.trials, report.runs,
            report.requeued ? fmt::format(" ({} unfinished runs queued again)", report.requeued)
                            : "");
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
