#pragma once
// The dashboard's HTTP server, with one way in besides a socket: answer_bytes() takes what a
// client sent on one connection and returns what the server would have sent back, through the
// same request-line, header and query parsing (cpp-httplib's), the same pre-routing token
// check, router and handlers as a connection of run(). cpp-httplib has no public entry that
// takes a request without a socket; its protected process_request() is the one a connection
// goes through, so this subclass calls that. The fuzz harness of serve's requests
// (tests/fuzz/fuzz_serve_request.cpp) uses it: what it fuzzes is what the server runs.

#include <httplib.h>

#include <string_view>

#include "serve/connection_answers.hpp"

namespace slamtune::serve {

class ByteAnsweringServer : public httplib::Server {
 public:
  // The requests in `connection` one after another (keep-alive, as a socket would bring them,
  // until the bytes end, a request says "Connection: close" or the server's keep-alive count
  // is reached), and the server's answers to them. Not for a server that is listening: it
  // replaces the logger while it runs (the dashboard sets none).
  ConnectionAnswers answer_bytes(std::string_view connection);
};

}  // namespace slamtune::serve
