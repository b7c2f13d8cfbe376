#pragma once
// `slamtune serve`: an HTTP server (cpp-httplib) over one storage, opened read-only. Pages
// under /, the same data as JSON under /api/ (docs/usage/serve.md), a run's files under
// /runs/ID/files/. Every request gets its answer or a status with a reason (400 for what cannot
// be read, 401 without the token, 404 for what is not there): a handler's exception never ends
// the server.

#include <memory>
#include <string>
#include <string_view>

#include "serve/connection_answers.hpp"
#include "serve/serve_options.hpp"

namespace slamtune::serve {

class DashboardServer {
 public:
  // Opens the storage read-only and reads the study file, if any (InputError on either).
  explicit DashboardServer(const ServeOptions& options);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  // Binds the socket; returns the port (the free one chosen for port 0). InputError when the
  // address cannot be bound (taken, not local).
  int bind();
  // Serves until stop() (from another thread or a signal handler's thread).
  void run();
  void stop();
  // What the server answers to the bytes a client sent on one connection, without a socket:
  // the same parsing and routing as run()'s connections (the fuzz harness of its requests).
  ConnectionAnswers answer_bytes(std::string_view connection);
  // "http://HOST:PORT" once bound.
  std::string url() const;
  // The storage URL being read.
  std::string storage_url() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace slamtune::serve
