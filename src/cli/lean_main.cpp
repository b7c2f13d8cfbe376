// slamtune: the command users type. The trajectory verbs (ape, rpe, drift, traj) run here, in a
// program that links only the core and trajectory code, so a call starts in about a
// millisecond instead of the ~20 ms the dynamic loader spends mapping the libraries of the
// study, plot and export code (cairo with X11 and fontconfig, xlsxwriter with minizip and
// crypto, SQLite, ...). Every other call, a figure (--plot) or the top-level --help is handed
// to slamtune-full beside this program with execv: same process, same arguments, same exit
// code, so nothing downstream can tell the two apart.
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "cli/run_app.hpp"
#include "cli/version.hpp"
#include "core/input_error.hpp"

namespace {

// The verbs compiled into this program (the verb files listed in src/cli/CMakeLists.txt).
constexpr std::array<std::string_view, 4> kLeanVerbs = {"ape", "rpe", "drift", "traj"};

bool runs_here(int argc, char** argv) {
  if (argc < 2) return false;  // usage: the full program lists every verb
  const std::string_view first = argv[1];
  bool lean_verb = false;
  for (const auto verb : kLeanVerbs) lean_verb = lean_verb || first == verb;
  if (!lean_verb) return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--plot" || arg.starts_with("--plot=")) return false;  // figures need cairo
  }
  return true;
}

// Studies of a million trials build a few hundred megabytes of small objects, and on the
// machines measured (bench/cluster.md) a quarter of `export` and `report` went to page faults:
// glibc's transparent huge pages for malloc (glibc >= 2.35; a no-op where the kernel's THP is
// off) took export of a million trials from 3.3 s to 2.2 s. A user's own GLIBC_TUNABLES wins.
// slamtune-full takes the setting out of its environment at start (kTunablesSetByLauncher),
// so the SLAM programs and tools it starts run as they would anywhere.
void use_huge_pages_for_malloc() {
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  setenv(slamtune::cli::kTunablesSetByLauncher, "1", 1);
}

std::filesystem::path full_program() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : self.parent_path()) / "slamtune-full";
}

}  // namespace

int main(int argc, char** argv) {
  // CLI11 answers --version by throwing; the first throw in a static program sorts every unwind
  // table entry (19 million instructions, most of the start-up), so the answer is printed here.
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::cout << "slamtune " << slamtune::cli::kVersion << "\n";
    return slamtune::kExitOk;
  }
  if (runs_here(argc, argv)) return slamtune::cli::run_app(argc, argv);
  const auto full = full_program();
  use_huge_pages_for_malloc();
  execv(full.c_str(), argv);
  std::cerr << "slamtune: error: cannot start " << full.string() << " (" << std::strerror(errno)
            << "); it runs every verb but ape, rpe, drift and traj, and is installed beside "
               "slamtune: rebuild (scripts/build.sh) or reinstall both programs\n";
  return slamtune::kExitFailure;
}
