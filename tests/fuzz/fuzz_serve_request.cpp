// `slamtune serve`'s request handling: the bytes a client sends on one connection (request
// line, path, query, headers; several requests when kept alive), through the server's own
// parsing and router (DashboardServer::answer_bytes, the code a socket's connection runs) over a
// small stored study. Properties, for every input:
// - every answer is an HTTP/1.1 status line with a status below 500: a handler's failure on
//   bad input is a 400 or a 404 with its reason, never an internal error;
// - a server started with a token answers 401 to every request whose bytes do not hold the
//   token: no path, query or header trick reaches a page without it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "serve/dashboard_server.hpp"
#include "storage/storage.hpp"

namespace slamtune::fuzz {
namespace {

constexpr std::string_view kToken = "fuzz-token-1234";

// Study "api" (three trials: complete, failed, pending; runs with files, one a link out of
// its folder) and study "a/b" (a name with a slash, which the routes match greedily).
std::string make_storage() {
  const auto dir = scratch_dir() / "serve";
  const auto workdir = dir / "runs" / "run-1";
  std::filesystem::create_directories(workdir);
  std::ofstream(workdir / "stderr.log") << "line one\n<script>x</script>\n";
  std::ofstream(workdir / "trajectory.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n";
  std::ofstream(dir / "outside.txt") << "not a file of any run\n";
  std::filesystem::create_symlink(dir / "outside.txt", workdir / "escape.txt");
  const std::string url = "sqlite:" + (dir / "serve.db").string();
  auto store = storage::open_storage(url);
  const auto id = store->open_study("api").id;
  store->open_study("a/b");
  const auto worker = store->register_worker(id).id;
  for (int i = 0; i < 3; ++i) {
    const auto trial = store->add_trial(id, {"train", Config{{"noise", 0.1 * (i + 1)}}, "", {}});
    const storage::RunSpec spec{"seq", "/nowhere/seq", 0, 10, 3, 1.0, 0};
    store->enqueue_runs(trial.id, std::span(&spec, 1));
    if (i == 2) continue;  // pending: its run stays queued
    const auto run = store->claim_run(id, worker);
    storage::RunResultRecord result;
    result.workdir = workdir.string();
    result.stderr_log = (workdir / "stderr.log").string();
    result.trajectory = (workdir / "trajectory.txt").string();
    result.stdout_log = (workdir / "escape.txt").string();
    result.wall_seconds = 1.5;
    result.outcome = i == 0 ? target::Outcome::ok : target::Outcome::crashed;
    if (i == 0) result.metrics = {{"ate_rmse", 2.5}};
    result.cause = i == 0 ? "" : "exit 3";
    store->finish_run(run->id, worker, result);
    if (i == 0)
      store->set_trial_state(trial.id, storage::TrialState::complete, 2.5);
    else
      store->set_trial_state(trial.id, storage::TrialState::failed);
  }
  return url;
}

std::unique_ptr<serve::DashboardServer> make_server(const std::string& url,
                                                    std::string_view token) {
  serve::ServeOptions options;
  options.storage = url;
  options.port = 0;
  options.token = std::string(token);
  return std::make_unique<serve::DashboardServer>(options);
}

// Every answer a status line, and no status of 500 or more.
void check_answers(const serve::ConnectionAnswers& answers, std::string_view input,
                   const char* server) {
  const auto request = std::string(input.substr(0, 300));
  if (!answers.statuses.empty() && !answers.bytes.starts_with("HTTP/1.1 ")) {
    violated(std::string(server) + ": an answer without a status line: " +
             answers.bytes.substr(0, 80) + "\n(request: " + request + ")");
  }
  for (const int status : answers.statuses) {
    if (status < 100 || status >= 500) {
      violated(std::string(server) + ": status " + std::to_string(status) +
               " (an internal error, not an answer to bad input): " + answers.bytes.substr(0, 600) +
               "\n(request: " + request + ")");
    }
  }
}

}  // namespace
}  // namespace slamtune::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slamtune;
  static const std::string url = fuzz::make_storage();
  static const auto open = fuzz::make_server(url, "");
  static const auto guarded = fuzz::make_server(url, fuzz::kToken);
  // SLAMTUNE_FUZZ_SHOW=1: print what both servers answered (to read an input's effect).
  static const bool show = std::getenv("SLAMTUNE_FUZZ_SHOW") != nullptr;
  const auto input = fuzz::as_text(data, size);
  const auto open_answers = open->answer_bytes(input);
  fuzz::check_answers(open_answers, input, "server without a token");
  const auto answers = guarded->answer_bytes(input);
  if (show) {
    std::fprintf(stderr, "--- without a token:\n%s\n--- with a token:\n%s\n",
                 open_answers.bytes.substr(0, 2000).c_str(), answers.bytes.substr(0, 2000).c_str());
  }
  fuzz::check_answers(answers, input, "server with a token");
  if (input.find(fuzz::kToken) == std::string_view::npos) {
    for (std::size_t i = 0; i < answers.statuses.size(); ++i) {
      // 400, 413, 414, 416: httplib refused the request line, a header or a Range before the
      // token was looked at.
      const int status = answers.statuses[i];
      const bool refused_by_httplib =
          status == 400 || status == 413 || status == 414 || status == 416;
      if (answers.routed[i] || (status != 401 && !refused_by_httplib)) {
        fuzz::violated("status " + std::to_string(status) +
                       (answers.routed[i] ? " from a handler" : "") +
                       " of the server with a token, to a request without it:\n" +
                       std::string(input.substr(0, 300)));
      }
    }
  }
  return 0;
}
