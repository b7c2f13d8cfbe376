#include "serve/serve_options.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/input_error.hpp"

namespace slamtune::serve {

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.starts_with("127.");
}

void check_serve_options(const ServeOptions& options) {
  if (options.study_file.empty() && options.storage.empty()) {
    throw InputError("serve", 0, "give a study file (STUDY.yaml) or --storage URL");
  }
  if (options.port < 0 || options.port > 65535) {
    throw InputError(
        "--port", 0,
        fmt::format("{} is not a TCP port; use 1..65535 (0: any free port)", options.port));
  }
  if (options.host.empty()) throw InputError("--host", 0, "must not be empty");
  if (!is_loopback_host(options.host) && options.token.empty()) {
    throw InputError("--host", 0,
                     fmt::format("'{}' lets other machines connect: give --token T too (clients "
                                 "send it as header 'Authorization: Bearer T' or cookie "
                                 "slamtune_token=T)",
                                 options.host));
  }
  if (!options.token.empty()) {
    if (options.token.size() < 8) {
      throw InputError("--token", 0, "use at least 8 characters");
    }
    const bool printable = std::all_of(options.token.begin(), options.token.end(), [](char c) {
      return c > ' ' && c < 127 && c != ';' && c != ',' && c != '"' && c != '\\';
    });
    if (!printable) {
      throw InputError("--token", 0,
                       "use letters, digits and punctuation other than ; , \" and \\ (it travels "
                       "in a header and a cookie)");
    }
  }
}

}  // namespace slamtune::serve
