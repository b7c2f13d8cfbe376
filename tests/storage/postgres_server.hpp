#pragma once
// A real PostgreSQL server for tests: scripts/postgres-private.sh runs it on 127.0.0.1 with its
// data in <build>/test-postgres. Under ctest the 'postgres' fixture starts it once before the
// tests that need it and stops it after them; a test binary run by hand starts it itself and
// stops it at exit. Every test gets a database of its own. When the server cannot start, the
// test fails with the script's reason: it never passes silently.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

namespace slamtune::testing {

inline std::string run_command(const std::string& command, int* status = nullptr) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen((command + " 2>&1").c_str(), "r"), ::pclose);
  if (!pipe) return out;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe.get())) out += buffer.data();
  const int code = ::pclose(pipe.release());
  if (status) *status = code;
  return out;
}

class PostgresServer {
 public:
  static const std::filesystem::path& folder() {
    static const std::filesystem::path dir =
        std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-postgres";
    return dir;
  }
  static std::string script() {
    return std::string("bash ") + SLAMTUNE_SOURCE_DIR + "/scripts/postgres-private.sh";
  }

  // The server's base URL (database 'slamtune'), starting the server when it is not running.
  // An empty string means it could not start; `why` then says what the script printed.
  static std::string base_url(std::string* why = nullptr) {
    static PostgresServer server;
    if (why) *why = server.error_;
    return server.url_;
  }

  // A fresh, empty database on the server, as a storage URL; "" (and a failed test) if the
  // server is not there.
  static std::string fresh_database() {
    std::string why;
    const std::string base = base_url(&why);
    if (base.empty()) {
      ADD_FAILURE() << "no PostgreSQL server for the test: " << why;
      return "";
    }
    std::random_device device;
    std::string name = "t";
    name += std::to_string(device());
    name += std::to_string(device());
    int status = 0;
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of literal + string.
    std::string command = "psql '";
    command += base;
    command += "' -qAt -c 'CREATE DATABASE ";
    command += name;
    command += "'";
    const std::string out = run_command(command, &status);
    if (status != 0) {
      ADD_FAILURE() << "cannot create a test database: " << out;
      return "";
    }
    return base.substr(0, base.rfind('/') + 1) + name;
  }

  static std::string psql(const std::string& url, const std::string& sql) {
    return run_command("psql '" + url + "' -qAt -c \"" + sql + "\"");
  }

  static bool restart() {
    int status = 0;
    run_command(script() + " restart " + folder().string(), &status);
    return status == 0;
  }

 private:
  PostgresServer() {
    const auto url_file = folder() / "url";
    int status = 0;
    if (std::filesystem::exists(folder() / "port")) {
      std::ifstream in(folder() / "port");
      std::string port;
      in >> port;
      run_command("pg_isready -q -h 127.0.0.1 -p " + port, &status);
      if (status == 0) {
        url_ = "postgresql://slamtune@127.0.0.1:" + port + "/slamtune";
        return;
      }
    }
    const std::string out = run_command(script() + " up " + folder().string(), &status);
    if (status != 0) {
      error_ = out;
      return;
    }
    url_ = out.substr(out.rfind("postgresql://"));
    while (!url_.empty() && (url_.back() == '\n' || url_.back() == ' ')) url_.pop_back();
    started_here_ = true;
  }
  ~PostgresServer() {
    if (started_here_ && !std::getenv("SLAMTUNE_KEEP_TEST_POSTGRES"))
      run_command(script() + " down " + folder().string());
  }

  std::string url_;
  std::string error_;
  bool started_here_ = false;
};

}  // namespace slamtune::testing
