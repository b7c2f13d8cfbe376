// A second `slamtune serve` on the port a first one holds exits 2 (serve.md), instead of
// listening beside it and taking every other connection.
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using ServePort = CliTest;

TEST_F(ServePort, ASecondServerOnATakenPortExitsTwo) {
  sequence();
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
  ASSERT_EQ(slamtune("run --target t.yaml --sequence seq --storage sqlite:runs.db").exit_code, 0);
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  const std::string serve =
      program("slamtune") + "serve --storage sqlite:runs.db --port " + std::to_string(port);
  // The first server in the background; this test ends it by its pid.
  ASSERT_EQ(shell(serve + " > first.log 2>&1 & echo $! > first.pid", dir).exit_code, 0);
  bool listening = false;
  for (int i = 0; i < 100 && !listening; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    listening = read_file(dir / "first.log").find("serve: http://") != std::string::npos;
  }
  const auto second = shell("timeout 20 " + serve, dir);
  const std::string pid = read_file(dir / "first.pid");
  shell("kill " + pid.substr(0, pid.find('\n')), dir);
  ASSERT_TRUE(listening) << read_file(dir / "first.log");
  EXPECT_EQ(second.exit_code, 2) << second.text;
  EXPECT_TRUE(second.has("slamtune: error: --port: cannot listen on")) << second.text;
}

}  // namespace
}  // namespace slamtune::cli_test
