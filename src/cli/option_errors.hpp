#pragma once
// The command-line parser's errors in the house format, for both slamtune programs and stvo:
// `PROGRAM: error: OPTION: what to change`, exit 2. CLI11 words them for developers ("Could not
// convert: --frames = abc", "At Most 1 required but received 2"); these say what to type.

#include <CLI/CLI.hpp>
#include <string>

namespace slamtune::cli {

// Every option of `app` and its subcommands that takes an unsigned number (a count, a seed)
// refuses a negative value, which CLI11 would otherwise wrap to 2^64 - n.
void refuse_negative_unsigned_options(CLI::App& app);

// The message of a parse error (not --help or --version), without the "PROGRAM: error: " head.
std::string option_error_message(const CLI::ParseError& error);

// Prints --help/--version output, or "PROGRAM: error: MESSAGE" for an error; returns the exit
// code (0 for help, 2 for an error).
int report_parse_error(CLI::App& app, const CLI::ParseError& error, const std::string& program);

}  // namespace slamtune::cli
