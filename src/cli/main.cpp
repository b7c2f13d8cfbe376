// slamtune-full: every verb of slamtune (studies, targets, synth, reports and the trajectory
// verbs with --plot). Users call `slamtune`, which runs the trajectory verbs itself and hands
// everything else to this program (see lean_main.cpp).
#include "cli/run_app.hpp"

int main(int argc, char** argv) {
  slamtune::cli::forget_launcher_tunables();
  return slamtune::cli::run_app(argc, argv);
}
