// slamtune schema study|target: the JSON Schema (draft 7) of study and target files, for
// editors (the YAML language server: `# yaml-language-server: $schema=...`) and for other tools;
// --markdown prints the reference page docs/usage/study-file.md or target-file.md is.
#include <iostream>
#include <memory>
#include <string>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "core/schema_markdown.hpp"
#include "studyfile/study_file_schema.hpp"
#include "target/target_file_schema.hpp"

namespace {

struct SchemaOptions {
  std::string file;
  bool markdown = false;
};

const char* kStudyIntro =
    "A study file says what to tune, on what, and how: the SLAM system (`target:`), the "
    "sequences, the parameters to tune (`space:`) and the steps of the pipeline. slamtune checks "
    "it against this schema before anything runs; each problem names the file, line and column, "
    "the key path and what to change. Editors with the YAML language server (VS Code's YAML "
    "extension, Neovim's yamlls, JetBrains) complete and check a study file whose first line names "
    "the schema, a path relative to the file (as `examples/*.yaml` do) or a URL:\n\n"
    "```yaml\n# yaml-language-server: $schema=../docs/schema/study.schema.json\n```\n\n"
    "`docs/schema/study.schema.json` is what `slamtune schema study` prints.";

const char* kTargetIntro =
    "A target file describes a SLAM system run as a black box (docs/usage/run.md, Target files); "
    "a study "
    "names it with `target: FILE` or holds the same keys inline. Editors check it when it starts "
    "with\n\n```yaml\n# yaml-language-server: $schema=../docs/schema/target.schema.json\n```\n\n"
    "`docs/schema/target.schema.json` is what `slamtune schema target` prints.";

void add_schema(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SchemaOptions>();
  CLI::App* sub = app.add_subcommand(
      "schema", "Print the JSON Schema (draft 7) of study or target files, for editors and tools.");
  sub->add_option("file", options->file, "study or target")
      ->required()
      ->check(CLI::IsMember({"study", "target"}));
  sub->add_flag("--markdown", options->markdown,
                "print the reference page (docs/usage/study-file.md, target-file.md) instead");
  sub->callback([options, &exit_code] {
    const bool study = options->file == "study";
    const auto& schema = study ? slamtune::studyfile::study_file_schema_json()
                               : slamtune::target::target_file_schema_json();
    if (options->markdown) {
      std::cout << slamtune::schema_markdown(schema, study ? "Study files" : "Target files",
                                             study ? kStudyIntro : kTargetIntro);
    } else {
      std::cout << schema.dump(2) << "\n";
    }
    exit_code = slamtune::kExitOk;
  });
}

const slamtune::cli::VerbRegistrar registrar{95, "schema", add_schema};

}  // namespace
