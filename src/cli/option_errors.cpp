#include "cli/option_errors.hpp"

#include <iostream>
#include <regex>

#include "core/input_error.hpp"

namespace slamtune::cli {
namespace {

void refuse_negative(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_name().rfind("UINT", 0) != 0) continue;
    option->check(CLI::Validator(
        [](std::string& value) -> std::string {
          if (value.empty() || value.front() != '-') return "";
          return "must be 0 or more, got '" + value + "'";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) refuse_negative(*sub);
}

}  // namespace

void refuse_negative_unsigned_options(CLI::App& app) {
  refuse_negative(app);
}

std::string option_error_message(const CLI::ParseError& error) {
  const std::string text = error.what();
  std::smatch m;
  static const std::regex conversion("Could not convert: (\\S+) = (.*)");
  if (std::regex_search(text, m, conversion))
    return m[1].str() + ": '" + m[2].str() + "' is not a value it takes (--help says which)";
  static const std::regex at_most("(\\S+): At Most (\\d+) required but received (\\d+)");
  if (std::regex_search(text, m, at_most))
    return m[1].str() + ": given " + m[3].str() + " times; give it at most " + m[2].str() +
           (m[2].str() == "1" ? " time" : " times");
  static const std::regex at_most_nameless("At Most (\\d+) required but received (\\d+)");
  if (std::regex_search(text, m, at_most_nameless))
    return "an option was given " + m[2].str() + " times; give it at most " + m[1].str() +
           " (--help lists the options)";
  static const std::regex missing_file("(\\S+): File does not exist: (.*)");
  if (std::regex_search(text, m, missing_file))
    return m[1].str() + ": file '" + m[2].str() + "' does not exist";
  static const std::regex missing_folder("(\\S+): Directory does not exist: (.*)");
  if (std::regex_search(text, m, missing_folder))
    return m[1].str() + ": folder '" + m[2].str() + "' does not exist";
  static const std::regex required("(\\S+) is required");
  if (std::regex_search(text, m, required) && error.get_name() == "RequiredError")
    return m[1].str() + " is required: add it (--help says what it takes)";
  static const std::regex not_expected("The following arguments? (?:was|were) not expected: (.*)");
  if (std::regex_search(text, m, not_expected))
    return "'" + m[1].str() + "' is not an option or argument of this verb (--help lists them)";
  if (error.get_name() == "ValidationError") return text;  // "OPTION: what is wrong"
  return text + " (--help lists the options)";
}

int report_parse_error(CLI::App& app, const CLI::ParseError& error, const std::string& program) {
  if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version
  std::cerr << program << ": error: " << option_error_message(error) << "\n";
  return kExitBadInput;
}

}  // namespace slamtune::cli
