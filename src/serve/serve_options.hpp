#pragma once
// What `slamtune serve` is told: where the studies are, and where and to whom it listens.

#include <cstdint>
#include <string>

namespace slamtune::serve {

struct ServeOptions {
  std::string study_file;  // a study YAML (its storage: and its figures), or empty
  std::string storage;     // storage URL; overrides the study file's
  std::string host = "127.0.0.1";
  int port = 8080;    // 0: any free port (tests, bench)
  std::string token;  // required of every request when set; needed for a non-loopback host
};

// 127.0.0.0/8, ::1 and "localhost": only this machine can connect.
bool is_loopback_host(const std::string& host);

// InputError naming the option at fault: no study file and no storage, a port outside 0..65535,
// a non-loopback host without --token, a token shorter than 8 characters or with characters
// that cannot travel in a header or a cookie.
void check_serve_options(const ServeOptions& options);

}  // namespace slamtune::serve
