// slamtune recommend: the study's answer, one config or "keep the default", with the held-out
// evidence per test sequence; --write puts the config in the target's own settings format.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "exec/study_setup.hpp"
#include "method/recommendation.hpp"
#include "method/study_commands.hpp"

namespace studyfile = slamtune::studyfile;
namespace exec = slamtune::exec;

namespace {

const slamtune::cli::VerbRegistrar reg{
    47, "recommend", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file, storage, write, prefer;
        bool json = false;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "recommend",
          "The study's answer: the validated config, or keep the default when no candidate is "
          "better with evidence; with the error reduction, 95 % CI and p-value per test sequence");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--storage", args->storage, "storage URL (default: the file's storage:)");
      sub->add_flag("--json", args->json, "print one JSON object");
      sub->add_option("--prefer", args->prefer,
                      "in a study that trades accuracy for speed: which survivor of the race to "
                      "recommend, accuracy, speed or balanced (default: the validate step's "
                      "prefer:, else balanced)");
      sub->add_option("--write", args->write,
                      "write the recommended config (or the default) as the target's settings "
                      "file (ORB-SLAM2: its template patched; stvo: a parameter file)");
      sub->callback([args, &exit_code] {
        namespace method = slamtune::method;
        std::optional<studyfile::Prefer> prefer;
        if (!args->prefer.empty()) {
          prefer = studyfile::prefer_from_string(args->prefer);
          if (!prefer) {
            throw slamtune::InputError(
                fmt::format("--prefer: '{}' is not a preference: use accuracy, speed or balanced",
                            args->prefer));
          }
        }
        const auto file = studyfile::load_study_file(args->file);
        const auto results = method::load_study_results(file, args->storage);
        const auto rec = method::recommend(file, results, 0.05, prefer);
        if (args->json) {
          std::cout << method::recommendation_json(rec).dump(2) << "\n";
        } else {
          for (const auto& line : method::recommendation_lines(rec)) std::cout << line << "\n";
        }
        if (!args->write.empty()) {
          const auto prepared = exec::prepare_study(file);
          const slamtune::Config values =
              rec.use_config && rec.candidate ? rec.candidate->config : slamtune::Config{};
          const std::string text = prepared.target->settings_text(values);
          std::ofstream out(args->write, std::ios::binary);
          if (!(out << text) || !out.flush()) {
            throw slamtune::InputError(args->write, 0, "cannot write the settings file here");
          }
          std::cerr << "slamtune: wrote " << (rec.use_config ? "the recommended" : "the default")
                    << " config to " << args->write << "\n";
        }
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
