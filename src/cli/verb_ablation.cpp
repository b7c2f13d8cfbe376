// slamtune ablation: which of the changes from the default to a config carry its gain (the
// greedy ablation path, analysis/ablation_path.hpp). Runs the study file's ablation step, or one
// made from the options; the options override the step's settings.
#include <iostream>
#include <memory>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "method/study_commands.hpp"

namespace studyfile = slamtune::studyfile;

namespace {

const slamtune::cli::VerbRegistrar reg{
    48, "ablation", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file, from = "default", to, name = "ablation";
        std::vector<std::string> sequences;
        std::size_t repeats = 0;
        slamtune::method::StudyRunOptions run;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "ablation",
          "Which changes from the default to a config carry its gain: a greedy path of single "
          "changes on the same sequences x seeds; changes without a significant gain are "
          "passengers");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--from", args->from, "source config: default (the only one)")
          ->capture_default_str();
      sub->add_option("--to", args->to,
                      "recommended (the race's winner) or a config NAME=VALUE,NAME=VALUE "
                      "(default: the study file's ablation step, else recommended)");
      sub->add_option("--sequences", args->sequences,
                      "sequences a,b,... or 'validation' (default: the step's, else the "
                      "validation sequences)")
          ->delimiter(',');
      sub->add_option("--repeats", args->repeats, "seeds per sequence (default: the step's, 5)");
      sub->add_option("--name", args->name, "the step's name")->capture_default_str();
      sub->add_option("--storage", args->run.storage, "storage URL (default: the file's storage:)");
      sub->add_option("--jobs,-j", args->run.jobs, "parallel runs (default: the file's workers:)");
      sub->add_option("--work", args->run.work_root, "folder for run workdirs");
      sub->callback([args, &exit_code] {
        namespace method = slamtune::method;
        if (args->from != "default") {
          throw slamtune::InputError("--from", 0,
                                     "'" + args->from + "': only 'default' is a source config");
        }
        auto file = studyfile::load_study_file(args->file);
        studyfile::AblationStep* step = nullptr;
        for (auto& s : file.steps) {
          if (auto* a = std::get_if<studyfile::AblationStep>(&s); a && a->name == args->name)
            step = a;
        }
        if (!step) {
          studyfile::AblationStep added;
          added.name = args->name;
          file.steps.push_back(added);
          file.step_lines.push_back(0);
          step = &std::get<studyfile::AblationStep>(file.steps.back());
        }
        // "validation" names the last validate step's sequences (the step's default).
        if (args->sequences == std::vector<std::string>{"validation"}) args->sequences.clear();
        if (!args->sequences.empty()) {
          for (const auto& name : args->sequences) {
            if (!file.find_sequence(name)) {
              throw slamtune::InputError("--sequences", 0,
                                         "'" + name + "' is not a sequence of " + args->file);
            }
          }
          step->sequences = args->sequences;
        }
        if (args->repeats > 0) step->repeats = args->repeats;
        if (!args->to.empty() && args->to != "recommended") {
          step->to_recommended = false;
          step->to.clear();
          std::size_t start = 0;
          while (start <= args->to.size()) {
            const auto comma = std::min(args->to.find(',', start), args->to.size());
            const std::string item = args->to.substr(start, comma - start);
            const auto eq = item.find('=');
            if (eq == std::string::npos || eq == 0) {
              throw slamtune::InputError("--to", 0,
                                         "'" + item +
                                             "' is not NAME=VALUE (e.g. --to "
                                             "ORBextractor.iniThFAST=10,Stereo.TH_ORB=110)");
            }
            const std::string value = item.substr(eq + 1);
            slamtune::ParamValue parsed = value;
            if (const auto i = slamtune::parse_int64(value)) {
              parsed = *i;
            } else if (const auto d = slamtune::parse_finite_double(value)) {
              parsed = *d;
            } else if (value == "true" || value == "false") {
              parsed = value == "true";
            }
            step->to[item.substr(0, eq)] = parsed;
            start = comma + 1;
          }
        }
        args->run.only_step = step->name;
        exit_code = method::run_study(std::move(file), args->run, std::cout);
      });
    }};

}  // namespace
