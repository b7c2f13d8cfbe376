// How a finished local study looks to its user: `study status` shows the one process that ran
// it (not a stopped "worker" per batch of runs), and the dashboard's studies page shows the
// study's answer (here "keep the default"), not the training's best objective.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

// The body of GET `path` from 127.0.0.1:`port` ("" when nothing answers).
std::string http_get(int port, const std::string& path) {
  const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
  if (sock < 0) return "";
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (::connect(sock, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
    const std::string request =
        "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (::send(sock, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      for (ssize_t n; (n = ::recv(sock, buffer, sizeof(buffer), 0)) > 0;)
        response.append(buffer, static_cast<std::size_t>(n));
    }
  }
  ::close(sock);
  const auto body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

using LocalStudyView = CliTest;

TEST_F(LocalStudyView, StatusShowsOneProcessAndTheDashboardShowsTheAnswer) {
  sequence("train", 1);
  const std::string validation = validation_sequences();
  sequence("test", 3);
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
  // Every trained noise is at or above the default's 0.1: no candidate beats the default.
  write_file(
      dir / "study.yaml",
      "study: s\nworkers: 2\ntarget: t.yaml\n"
      "sequences: {train: train, test: test, " +
          validation +
          "}\nspace:\n"
          "  noise: {type: float, min: 0.1, max: 0.6}\nsteps:\n"
          "  - baseline: {sequences: [train, test], repeats: 2}\n"
          "  - train: {sequences: [train], optimizer: {kind: random}, budget: {runs: 6},\n"
          "            parameters: space}\n"
          "  - select: {top: 1, fallback: best}\n"
          "  - validate: {sequences: [v1, v2, v3, v4, v5], candidates: 1, require_eq_4_1: false,\n"
          "               repeats: 2}\n"
          "  - test: {sequences: [test], repeats: 2}\n");
  const auto run = slamtune("study run study.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.text;

  const auto status = slamtune("study status study.yaml");
  ASSERT_EQ(status.exit_code, 0) << status.text;
  EXPECT_TRUE(status.has("worker processes (1 in all)")) << status.text;

  const auto recommend = slamtune("recommend study.yaml");
  EXPECT_TRUE(recommend.has("keep the default")) << recommend.text;

  // The dashboard on a port of its own choosing; the test ends it by its pid.
  const std::string serve = program("slamtune") + "serve study.yaml --port 0";
  ASSERT_EQ(shell(serve + " > serve.log 2>&1 & echo $! > serve.pid", dir).exit_code, 0);
  int port = 0;
  for (int i = 0; i < 100 && port == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string log = read_file(dir / "serve.log");
    const auto at = log.find("serve: http://127.0.0.1:");
    if (at != std::string::npos) port = std::atoi(log.c_str() + at + 24);
  }
  std::string api, page;
  if (port > 0) {
    api = http_get(port, "/api/studies");
    page = http_get(port, "/");
  }
  const std::string pid = read_file(dir / "serve.pid");
  shell("kill " + pid.substr(0, pid.find('\n')), dir);
  ASSERT_GT(port, 0) << read_file(dir / "serve.log");
  const auto studies = nlohmann::json::parse(api, nullptr, false);
  ASSERT_TRUE(studies.is_array() && studies.size() == 1) << api;
  EXPECT_EQ(studies[0]["answer"], "keep the default") << api;
  EXPECT_NE(page.find("<th>answer</th>"), std::string::npos) << page;
  EXPECT_NE(page.find(">keep the default</td>"), std::string::npos) << page;
}

}  // namespace
}  // namespace slamtune::cli_test
