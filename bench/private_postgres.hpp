#pragma once
// For the storage benchmarks: the URL given with --storage, or a private PostgreSQL server
// started with scripts/postgres-private.sh in a temporary folder and stopped at exit, or when
// the benchmark is killed.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace slamtune::bench {

class PrivatePostgres {
 public:
  PrivatePostgres() {
    dir_ = std::filesystem::temp_directory_path() /
           ("slamtune-bench-pg-" + std::to_string(::getpid()));
    const std::string command = std::string("bash ") + SLAMTUNE_SOURCE_ROOT_DIR +
                                "/scripts/postgres-private.sh up " + dir_.string();
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
    char line[512] = {};
    while (pipe && std::fgets(line, sizeof line, pipe.get())) url_ = line;
    while (!url_.empty() && (url_.back() == '\n' || url_.back() == ' ')) url_.pop_back();
    if (url_.rfind("postgresql://", 0) != 0)
      throw std::runtime_error("could not start a private PostgreSQL server in " + dir_.string());
    // A benchmark stopped by Ctrl-C or kill runs no destructor: a watcher in a session of its
    // own (out of reach of the terminal's Ctrl-C) stops the server once this process is gone.
    // After a normal exit the server is already down, and its folder too.
    const std::string watcher = "setsid sh -c 'while kill -0 " + std::to_string(::getpid()) +
                                " 2>/dev/null; do sleep 1; done; " + stop_command() +
                                "' >/dev/null 2>&1 </dev/null &";
    [[maybe_unused]] const int rc = std::system(watcher.c_str());
  }
  ~PrivatePostgres() { [[maybe_unused]] const int rc = std::system(stop_command().c_str()); }
  const std::string& url() const { return url_; }

 private:
  std::string stop_command() const {
    return std::string("bash ") + SLAMTUNE_SOURCE_ROOT_DIR + "/scripts/postgres-private.sh down " +
           dir_.string() + " && rm -rf " + dir_.string();
  }

  std::filesystem::path dir_;
  std::string url_;
};

}  // namespace slamtune::bench
