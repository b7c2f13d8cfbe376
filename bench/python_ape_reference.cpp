// The C++ side of bench/python_speed.py: slamtune::traj::evaluate_ape on a trajectory pair held
// in memory, timed as the Python call is, so the two figures compare the same work on the same
// data. The pair comes from the files python_speed.py writes (raw float64: n, then n stamps,
// n x 3 positions, n x 4 quaternions w x y z); building the Trajectory objects is not timed.
//
//   python_ape_reference REF.bin EST.bin [--align sim3] [--repeats 7] [--stamps]   (--help)
//
// Prints one line per repeat ("ape_cpp_seconds 0.0421") and the median.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "traj/ape.hpp"

using namespace slamtune;

namespace {

traj::Trajectory read_raw(const std::string& file, bool with_stamps) {
  std::ifstream in(file, std::ios::binary);
  double count = 0;
  if (!in.read(reinterpret_cast<char*>(&count), sizeof count) || count < 1)
    throw std::runtime_error(file + ": not a file written by bench/python_speed.py");
  const auto n = static_cast<std::size_t>(count);
  std::vector<double> values(8 * n);
  if (!in.read(reinterpret_cast<char*>(values.data()),
               static_cast<std::streamsize>(values.size() * sizeof(double))))
    throw std::runtime_error(file + ": shorter than its pose count says");
  traj::Trajectory t;
  t.reserve(n, with_stamps);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &values[n + 3 * i];
    const double* q = &values[4 * n + 4 * i];
    const Eigen::Quaterniond orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    if (with_stamps)
      t.push_back(values[i], Eigen::Vector3d(p[0], p[1], p[2]), orientation);
    else
      t.push_back(Eigen::Vector3d(p[0], p[1], p[2]), orientation);
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"evaluate_ape on an in-memory pair (the C++ figure of bench/python_speed.py)"};
  std::string ref_file, est_file, align = "sim3";
  int repeats = 7;
  bool stamps = false;
  app.add_option("REF", ref_file, "reference written by python_speed.py")->required();
  app.add_option("EST", est_file, "estimate written by python_speed.py")->required();
  app.add_option("--align", align, "none, se3, sim3, scale or origin")->capture_default_str();
  app.add_option("--repeats", repeats, "timed calls")
      ->check(bench::at_least(1))
      ->capture_default_str();
  app.add_flag("--stamps", stamps, "give the poses their stamps (association by time)");
  CLI11_PARSE(app, argc, argv);

  const traj::Trajectory ref = read_raw(ref_file, stamps), est = read_raw(est_file, stamps);
  // As slamtune.ape calls it: per-pose errors kept (the Python result exposes them).
  const traj::ApeOptions options{.alignment = traj::parse_alignment(align), .keep_errors = true};
  std::vector<double> seconds;
  double rmse = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const traj::ApeResult result = traj::evaluate_ape(ref, est, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    rmse = result.stats.rmse;
    std::printf("ape_cpp_seconds %.6f\n", seconds.back());
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("ape_cpp_median_seconds %.6f\nrmse %.17g\nposes %zu\n", seconds[seconds.size() / 2],
              rmse, ref.size());
  return 0;
}
