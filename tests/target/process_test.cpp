#include "target/process.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <thread>

#include "fixture.hpp"

namespace slamtune::target {
namespace {

using slamtune::testing::program;
using slamtune::testing::TempDir;

ProcessOptions options_in(const TempDir& dir, std::vector<std::string> argv) {
  ProcessOptions options;
  options.argv = std::move(argv);
  options.workdir = dir / "work";
  options.stdout_file = dir / "out.log";
  options.stderr_file = dir / "err.log";
  return options;
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RunProcess, ExitCodeOutputAndWorkdir) {
  TempDir dir;
  auto options = options_in(dir, {"/bin/sh", "-c", "pwd; echo oops >&2; exit 7"});
  const ProcessResult result = run_process(options);
  EXPECT_EQ(result.termination, Termination::exited);
  EXPECT_EQ(result.exit_code, 7);
  EXPECT_EQ(read(dir / "out.log"), std::filesystem::canonical(dir / "work").string() + "\n");
  EXPECT_EQ(read(dir / "err.log"), "oops\n");
  EXPECT_GT(result.peak_rss_kb, 0);
  EXPECT_GT(result.wall_seconds, 0.0);
}

TEST(RunProcess, SignalIsKept) {
  TempDir dir;
  const auto result = run_process(options_in(dir, {program("fake_slam"), "--mode", "segv"}));
  EXPECT_EQ(result.termination, Termination::signaled);
  EXPECT_EQ(result.signal, SIGSEGV);
  EXPECT_EQ(signal_name(result.signal), "SIGSEGV");
  EXPECT_NE(tail_lines(dir / "err.log", 1).find("about to crash"), std::string::npos);
}

TEST(RunProcess, TimeoutEscalatesToSigkillForTheWholeGroup) {
  TempDir dir;
  // The program ignores SIGTERM, and a grandchild of the group would survive a plain kill.
  auto options = options_in(dir, {"/bin/sh", "-c",
                                  "trap '' TERM; sleep 1000 & " + program("fake_slam").string() +
                                      " --mode hang --ignore-term x; wait"});
  options.timeout = std::chrono::milliseconds(300);
  options.kill_grace = std::chrono::milliseconds(200);
  const auto start = std::chrono::steady_clock::now();
  const auto result = run_process(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.termination, Termination::timed_out);
  EXPECT_EQ(result.signal, SIGKILL);
  EXPECT_LT(seconds, 5.0);  // bounded: the drain does not wait for escaped pipes
}

TEST(RunProcess, OutputIsCappedButFullyDrained) {
  TempDir dir;
  auto options = options_in(dir, {program("fake_slam"), "--mode", "noisy", "--bytes", "4000000",
                                  "--truth", "/nonexistent"});
  options.output_cap_bytes = 100000;
  const auto result = run_process(options);
  EXPECT_EQ(result.termination, Termination::exited);
  EXPECT_EQ(result.exit_code, 4);  // reached its end, never blocked on a full pipe
  EXPECT_GE(result.stdout_bytes, 4000000u);
  const auto size = std::filesystem::file_size(dir / "out.log");
  EXPECT_GE(size, 100000u);
  EXPECT_LT(size, 100300u);  // the cap plus the truncation note
}

TEST(RunProcess, MissingProgramIsAStartFailure) {
  TempDir dir;
  auto result = run_process(options_in(dir, {"/nonexistent/slam"}));
  EXPECT_EQ(result.termination, Termination::failed_to_start);
  EXPECT_NE(result.start_error.find("No such file"), std::string::npos);
  result = run_process(options_in(dir, {"no-such-program-slamtune"}));
  EXPECT_EQ(result.termination, Termination::failed_to_start);
}

TEST(RunProcess, ArgumentsArriveLiterallyWithoutAShell) {
  TempDir dir;
  const std::vector<std::string> tricky{"1; rm -rf ~", "$(touch pwned)", "a b", "`id`", "*", ""};
  std::vector<std::string> argv{program("fake_slam"), "--args-out", (dir / "args").string(),
                                "--mode", "silent"};
  argv.insert(argv.end(), tricky.begin(), tricky.end());
  const auto result = run_process(options_in(dir, argv));
  EXPECT_EQ(result.exit_code, 0);
  const std::string text = read(dir / "args");
  std::vector<std::string> received;
  for (std::size_t start = 0, end; (end = text.find('\0', start)) != std::string::npos;
       start = end + 1)
    received.push_back(text.substr(start, end - start));
  ASSERT_EQ(received.size(), argv.size());
  for (std::size_t i = 0; i < tricky.size(); ++i) EXPECT_EQ(received[5 + i], tricky[i]);
  EXPECT_FALSE(std::filesystem::exists(dir / "work" / "pwned"));
}

TEST(RunProcess, MemoryLimitStopsTheChild) {
  TempDir dir;
  auto options = options_in(dir, {program("fake_slam"), "--mode", "memory"});
  options.memory_limit_bytes = 128u << 20;
  const auto result = run_process(options);
  EXPECT_EQ(result.termination, Termination::signaled);
  EXPECT_EQ(result.signal, SIGABRT);  // uncaught std::bad_alloc
  EXPECT_NE(tail_lines(dir / "err.log", 3).find("bad_alloc"), std::string::npos);
  EXPECT_LT(result.peak_rss_kb, 160 * 1024);
}

TEST(RunProcess, CancelKillsTheChild) {
  TempDir dir;
  std::atomic<bool> cancel{false};
  auto options = options_in(dir, {program("fake_slam"), "--mode", "hang"});
  options.cancel = &cancel;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const auto result = run_process(options);
  stopper.join();
  EXPECT_EQ(result.termination, Termination::cancelled);
  EXPECT_EQ(result.signal, SIGTERM);
}

TEST(TailLines, LastLinesOnly) {
  TempDir dir;
  std::ofstream(dir / "f") << "a\nb\nc\nd\n";
  EXPECT_EQ(tail_lines(dir / "f", 2), "c\nd");
  EXPECT_EQ(tail_lines(dir / "f", 10), "a\nb\nc\nd");
  EXPECT_EQ(tail_lines(dir / "missing", 2), "");
}

}  // namespace
}  // namespace slamtune::target
