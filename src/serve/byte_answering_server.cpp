#include "serve/byte_answering_server.hpp"

#include <algorithm>
#include <cstring>

namespace slamtune::serve {
namespace {

// A connection held in memory: reads come from the bytes given, writes are kept.
class MemoryConnection final : public httplib::Stream {
 public:
  explicit MemoryConnection(std::string_view incoming) : incoming_(incoming) {}

  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const auto n = std::min(size, incoming_.size() - position_);
    std::memcpy(ptr, incoming_.data() + position_, n);
    position_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    outgoing_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  // A client on this machine, as the loopback-only server sees its clients.
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 40000;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 8080;
  }
  // No descriptor: httplib's check that a socket fits select()'s set passes for -1.
  socket_t socket() const override { return INVALID_SOCKET; }

  bool exhausted() const { return position_ == incoming_.size(); }
  std::string take_outgoing() { return std::move(outgoing_); }

 private:
  std::string_view incoming_;
  std::size_t position_ = 0;
  std::string outgoing_;
};

}  // namespace

ConnectionAnswers ByteAnsweringServer::answer_bytes(std::string_view connection) {
  MemoryConnection stream(connection);
  ConnectionAnswers answers;
  // httplib calls the logger once per answer written, whatever wrote it (a handler, the error
  // handler, or its own 400 for a request it cannot parse).
  set_logger([&answers](const httplib::Request& req, const httplib::Response& res) {
    answers.statuses.push_back(res.status);
    answers.routed.push_back(!req.matches.empty());
  });
  // As httplib's process_server_socket: requests until the client is done, one asks to close,
  // or the keep-alive count is used up.
  for (std::size_t count = keep_alive_max_count_; count > 0 && !stream.exhausted(); --count) {
    bool connection_closed = false;
    const bool keep = process_request(stream, count == 1, connection_closed, {});
    if (!keep || connection_closed) break;
  }
  set_logger(nullptr);
  answers.bytes = stream.take_outgoing();
  return answers;
}

}  // namespace slamtune::serve
