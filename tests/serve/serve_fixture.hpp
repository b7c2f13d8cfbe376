#pragma once
// For the serve tests: a scratch folder per test (the report tests' one), a dashboard server
// running in this process on a free port, and HTTP requests to it (cpp-httplib's client).
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "../report/report_test_files.hpp"
#include "serve/dashboard_server.hpp"

namespace slamtune::serve::testing {

using report::testing::read_all;

// report_test_files.hpp's per-test folder (one per test and process), made.
inline std::filesystem::path per_test_dir(const std::string& prefix) {
  auto dir = report::testing::per_test_dir(prefix);
  std::filesystem::create_directories(dir);
  return dir;
}

// A response header's value, or "".
inline std::string header(const httplib::Headers& headers, const std::string& name) {
  const auto it = headers.find(name);
  return it == headers.end() ? std::string() : it->second;
}

// A DashboardServer on 127.0.0.1 and a free port, serving from a thread until destroyed.
class RunningServer {
 public:
  explicit RunningServer(ServeOptions options) {
    options.host = "127.0.0.1";
    options.port = 0;
    server_ = std::make_unique<DashboardServer>(options);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  int port() const { return port_; }
  std::string url() const { return server_->url(); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(30, 0);
    c.set_url_encode(false);  // paths are sent as written (the traversal tests need that)
    return c;
  }
  // GET path; status -1 when nothing answered.
  struct Answer {
    int status = -1;
    std::string body;
    httplib::Headers headers;
  };
  Answer get(const std::string& path, const httplib::Headers& headers = {}) const {
    auto c = client();
    const auto res = c.Get(path, headers);
    if (!res) return {};
    return {res->status, res->body, res->headers};
  }

 private:
  std::unique_ptr<DashboardServer> server_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace slamtune::serve::testing
