#include "synth/output_folder.hpp"

#include <system_error>

#include "core/input_error.hpp"

namespace slamtune::synth {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void make_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir.string(), 0,
                     "--out folder cannot be created (" + (ec ? ec.message() : "not a folder") +
                         "): choose a writable path");
}

}  // namespace slamtune::synth
