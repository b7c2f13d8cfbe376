#pragma once
// The verb-dispatching command line shared by both executables: `slamtune` (the trajectory
// verbs, started in a few milliseconds) and `slamtune-full` (every verb). Each builds its
// CLI::App from the verbs compiled into it (verb_registry) and maps errors to exit codes.

namespace slamtune::cli {

int run_app(int argc, char** argv);

}  // namespace slamtune::cli
