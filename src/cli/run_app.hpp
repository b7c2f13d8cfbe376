#pragma once
// The verb-dispatching command line shared by both executables: `slamtune` (the trajectory
// verbs, started in a few milliseconds) and `slamtune-full` (every verb). Each builds its
// CLI::App from the verbs compiled into it (verb_registry) and maps errors to exit codes.

namespace slamtune::cli {

int run_app(int argc, char** argv);

// Set by `slamtune` when it sets GLIBC_TUNABLES for slamtune-full (lean_main.cpp); slamtune-full
// then removes both from its environment (forget_launcher_tunables), so its children do not
// inherit a setting the user never made.
inline constexpr const char* kTunablesSetByLauncher = "SLAMTUNE_SET_GLIBC_TUNABLES";
void forget_launcher_tunables();

}  // namespace slamtune::cli
