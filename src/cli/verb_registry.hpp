#pragma once
// Each CLI verb lives in its own file and registers itself here at static-initialisation time,
// so adding a verb never means editing a central list. The verb files are compiled straight
// into the executable (not a static library), so no registrar is dropped by the linker.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace slamtune::cli {

// Adds the verb's subcommand to `app` and wires its callback. The callback returns the exit code.
using VerbFactory = std::function<void(CLI::App& app, int& exit_code)>;

struct Verb {
  int order = 0;  // position in --help: trajectory tools first, study verbs later
  std::string name;
  VerbFactory add;
};

std::vector<Verb>& verb_registry();

struct VerbRegistrar {
  VerbRegistrar(int order, std::string name, VerbFactory add);
};

}  // namespace slamtune::cli
