// The dashboard on a large study: builds a study of TRIALS trials with RUNS_PER_TRIAL finished
// runs each (a train step on one sequence, repeats 0..N-1; 5 % of the trials lose a run) through
// Storage into a temporary SQLite file, starts `slamtune serve`'s server in this process, and
// requests the study page and trials pages (several sorts, deep offsets) repeatedly. Prints p50/p95
// of the server time (its Server-Timing header) per request kind, the peak resident memory of the
// serving process, and how long a newly finished run takes to show (a writer stores it while a page
// long-polls).
//   serve_speed [--trials 100000] [--runs-per-trial 3] [--repeat 20] [--db FILE] [--reuse]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "bench_cli.hpp"
#include "method/study_results.hpp"
#include "serve/dashboard_server.hpp"
#include "serve/html_views.hpp"
#include "storage/storage.hpp"

using namespace slamtune;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The study file the server reads for the figures (only parsed, never run).
void write_study_file(const std::filesystem::path& path, const std::string& db) {
  std::ofstream(path) << "study: bench\nseed: 1\nworkers: 2\nstorage: sqlite:" << db << R"(
target: {kind: stvo}
sequences:
  seq-a: /data/seq-a
space:
  noise: {type: float, default: 0.2, min: 0.001, max: 0.25, log: true}
  window: {type: int, default: 10, min: 1, max: 50}
steps:
  - train: {name: rs, sequences: [seq-a], optimizer: {kind: random}, budget: {runs: 400000}}
)";
}

// What a real run stores: the metrics and file names of a scored run.
storage::RunResultRecord result_of(std::int64_t trial, int sequence, bool failed) {
  storage::RunResultRecord r;
  const std::string dir = "/work/runs/run-" + std::to_string(trial * 3 + sequence);
  r.workdir = dir;
  r.stdout_log = dir + "/stdout.log";
  r.stderr_log = dir + "/stderr.log";
  r.trajectory = dir + "/trajectory.txt";
  r.wall_seconds = 20.0 + static_cast<double>(trial % 7);
  r.cpu_seconds = 19.0;
  r.peak_rss_kb = 350'000;
  if (failed) {
    r.outcome = target::Outcome::crashed;
    r.cause = trial % 2 ? "killed by SIGSEGV" : "exit 3 (tracking lost)";
    r.exit_code = 3;
    r.stderr_tail = "stvo: tracking lost at frame 412\n";
    return r;
  }
  r.outcome = target::Outcome::ok;
  r.exit_code = 0;
  const double ate = 0.1 + 0.001 * static_cast<double>((trial * 7919 + sequence * 31) % 1000);
  r.metrics = {{"alignment", "se3"},     {"ate_max", 2 * ate},     {"ate_mean", ate},
               {"ate_median", ate},      {"ate_min", ate / 2},     {"ate_n", 1200},
               {"ate_rmse", ate},        {"ate_std", ate / 4},     {"frames_expected", 1200},
               {"frames_tracked", 1200}, {"tracked_fraction", 1.0}};
  return r;
}

void build_study(const std::string& db, std::int64_t trials, int runs_per_trial) {
  auto storage = storage::open_storage("sqlite:" + db);
  const auto study =
      storage
          ->open_study(
              "bench",
              {{"study_file", (std::filesystem::path(db).parent_path() / "bench.yaml").string()}})
          .id;
  const auto worker = storage->register_worker(study).id;
  for (std::int64_t i = 0; i < trials; ++i) {
    const Config config{{"noise", 0.001 + 0.249 * static_cast<double>(i % 997) / 997.0},
                        {"window", static_cast<std::int64_t>(1 + i % 50)}};
    const auto trial = storage->add_trial(
        study, {"rs", config, method::train_trial_key(i), {{"optimizer_id", i}}});
    std::vector<storage::RunSpec> specs;
    for (int s = 0; s < runs_per_trial; ++s) {
      specs.push_back({"seq-a", "/data/seq-a", 0, 1200, static_cast<std::uint64_t>(s), 1.0, s});
    }
    storage->enqueue_runs(trial.id, specs);
    const bool failed = i % 20 == 7;  // 5 % of the trials lose one run
    double sum = 0.0;
    for (int s = 0; s < runs_per_trial; ++s) {
      const auto run = storage->claim_run(study, worker);
      const auto r = result_of(i, s, failed && s == 1);
      if (const auto ate = r.ate_rmse()) sum += *ate;
      storage->finish_run(run->id, worker, r);
    }
    if (failed) {
      storage->set_trial_state(trial.id, storage::TrialState::failed);
    } else {
      storage->set_trial_state(trial.id, storage::TrialState::complete, sum / runs_per_trial);
    }
    if ((i + 1) % 10000 == 0) std::fprintf(stderr, "  %lld trials stored\n", (long long)(i + 1));
  }
}

long rss_kb(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(std::strlen(field)));
  }
  return -1;
}

double server_ms(const httplib::Result& res) {
  const auto timing = res->get_header_value("Server-Timing");
  const auto at = timing.find("dur=");
  return at == std::string::npos ? -1.0 : std::stod(timing.substr(at + 4));
}

struct Timings {
  std::vector<double> server, total;
  double percentile(std::vector<double> v, double p) const {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The dashboard (slamtune serve) on a large study: server time (p50/p95) of the study and "
      "trials pages, peak resident memory, and how soon a finished run shows.",
      "serve_speed"};
  std::int64_t trials = 100'000;
  int runs_per_trial = 3;
  int repeat = 20;
  std::string db;
  bool reuse = false;
  app.add_option("--trials", trials, "trials in the study")
      ->capture_default_str()
      ->check(bench::at_least<std::int64_t>(10));
  app.add_option("--runs-per-trial", runs_per_trial, "finished runs per trial")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("--repeat", repeat, "requests of each kind")
      ->capture_default_str()
      ->check(bench::at_least(2));
  app.add_option("--db", db, "study file (default: a temporary one, deleted at the end)");
  app.add_flag("--reuse", reuse, "keep an existing --db instead of building it again");
  CLI11_PARSE(app, argc, argv);

  const bool temporary = db.empty();
  if (temporary) {
    db = (std::filesystem::temp_directory_path() /
          ("slamtune-serve-bench-" + std::to_string(::getpid())) / "bench.db")
             .string();
  }
  std::filesystem::create_directories(std::filesystem::path(db).parent_path());
  write_study_file(std::filesystem::path(db).parent_path() / "bench.yaml", db);
  if (!reuse || !std::filesystem::exists(db)) {
    for (const auto* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
    // Built in a child process, so the peak memory printed below is the server's alone.
    const auto start = Clock::now();
    const pid_t child = fork();
    if (child == 0) {
      build_study(db, trials, runs_per_trial);
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "serve_speed: building the study failed\n");
      return 1;
    }
    std::printf("built %lld trials x %d runs through Storage in %.1f s (%.0f MB file)\n",
                (long long)trials, runs_per_trial, seconds_since(start),
                static_cast<double>(std::filesystem::file_size(db)) / 1e6);
  }
  // A writer's open adds the dashboard indexes to a file built before them (--reuse).
  storage::open_storage("sqlite:" + db).reset();
  const long rss_before = rss_kb("VmRSS:");

  serve::ServeOptions options;
  options.storage = "sqlite:" + db;
  options.port = 0;
  serve::DashboardServer server(options);
  const int port = server.bind();
  std::thread serving([&] { server.run(); });
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(120, 0);

  // The first study page draws the figures (collect_results over every run) in the background.
  auto start = Clock::now();
  auto first = client.Get("/studies/bench");
  const double first_seconds = seconds_since(start);
  std::smatch drawn;
  double draw_seconds = -1.0;
  for (int i = 0; i < 300 && draw_seconds < 0; ++i) {
    const auto page = client.Get("/studies/bench");
    if (page && std::regex_search(page->body, drawn, std::regex("Figures drawn in ([0-9.]+) s"))) {
      draw_seconds = std::stod(drawn[1].str());
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  if (draw_seconds < 0) {
    const auto why = client.Get("/api/studies/bench");
    std::printf("figures not drawn: %s\n",
                why ? nlohmann::json::parse(why->body)["figures"].dump().c_str() : "no answer");
  }
  std::printf("first study page: %.3f s (status %d); figures drawn in the background in %.2f s\n",
              first_seconds, first ? first->status : -1, draw_seconds);

  const std::int64_t deep = trials * 9 / 10;
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"study page (HTML)", "/studies/bench"},
      {"study (JSON)", "/api/studies/bench"},
      {"studies list", "/"},
      {"trials by number, first page", "/api/studies/bench/trials?sort=number&limit=50"},
      {"trials by number, offset 90%",
       "/api/studies/bench/trials?sort=number&limit=50&offset=" + std::to_string(deep)},
      {"trials by objective, first page", "/api/studies/bench/trials?sort=objective&limit=50"},
      {"trials by objective desc, offset 90%",
       "/api/studies/bench/trials?sort=objective&order=desc&limit=50&offset=" +
           std::to_string(deep)},
      {"trials by last finish", "/api/studies/bench/trials?sort=finished_at&order=desc&limit=50"},
      {"failed trials", "/api/studies/bench/trials?state=failed&limit=50&offset=1000"},
      {"study page, trials offset 90% by objective",
       "/studies/bench?sort=objective&limit=50&offset=" + std::to_string(deep)},
      {"trial page (deep)", "/studies/bench/trials/" + std::to_string(deep)},
  };
  std::printf("\n%-44s %9s %9s %9s\n", "request", "p50 ms", "p95 ms", "max ms");
  double worst_p95 = 0.0;
  for (const auto& [label, path] : kinds) {
    Timings t;
    for (int i = 0; i < repeat; ++i) {
      const auto res = client.Get(path);
      if (!res || res->status != 200) {
        std::fprintf(stderr, "serve_speed: %s answered %d\n", path.c_str(), res ? res->status : -1);
        return 1;
      }
      t.server.push_back(server_ms(res));
    }
    const double p95 = t.percentile(t.server, 0.95);
    worst_p95 = std::max(worst_p95, p95);
    std::printf("%-44s %9.1f %9.1f %9.1f\n", label.c_str(), t.percentile(t.server, 0.5), p95,
                t.percentile(t.server, 1.0));
  }

  // A finished run appearing: a writer stores one while a page long-polls the token.
  std::printf("\nnew finished run until the page knows (long poll) and has fetched it:\n");
  auto writer = storage::open_storage("sqlite:" + db);
  const auto info = writer->find_study("bench");
  const auto worker = writer->register_worker(info->id).id;
  std::vector<double> appear, after_change;
  for (int k = 0; k < 5; ++k) {
    const auto token = nlohmann::json::parse(client.Get("/api/studies/bench/token")->body)["token"]
                           .get<std::string>();
    const auto before =
        nlohmann::json::parse(client.Get("/api/studies/bench")->body)["runs"]["finished"];
    Clock::time_point stored_at;
    std::thread store([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      // A key of its own each time (a --reuse'd file holds the late trials of earlier runs).
      const auto key = "late-" + std::to_string(::getpid()) + "-" + std::to_string(k);
      const auto trial = writer->add_trial(
          info->id, {"rs", Config{{"noise", 0.3 + k}}, key, nlohmann::json::object()});
      const storage::RunSpec spec{"seq-a", "/data/seq-a", 0, 1200, 0, 1.0, 0};  // a new trial
      writer->enqueue_runs(trial.id, std::span(&spec, 1));
      const auto run = writer->claim_run(info->id, worker);
      writer->finish_run(run->id, worker, result_of(k, 0, false));
      stored_at = Clock::now();
    });
    httplib::Client poller("127.0.0.1", port);
    poller.set_read_timeout(30, 0);
    poller.Get("/api/studies/bench/token?since=" + serve::url_encode(token) + "&wait=20000");
    const auto after = client.Get("/api/studies/bench");
    const auto seen = Clock::now();
    // The study page right after a change: its summaries are computed again (not cached).
    const auto page = client.Get("/studies/bench");
    after_change.push_back(server_ms(page));
    store.join();
    const auto finished = nlohmann::json::parse(after->body)["runs"]["finished"];
    appear.push_back(std::max(0.0, std::chrono::duration<double>(seen - stored_at).count()));
    std::printf("  run %d: %.3f s (finished %lld -> %lld); study page then: %.1f ms\n", k,
                appear.back(), before.get<long long>(), finished.get<long long>(),
                after_change.back());
  }
  std::printf(
      "\nserver process: resident %ld MB before serving, peak %ld MB; worst p95 %.1f ms; "
      "slowest appearance %.3f s\n",
      rss_before / 1024, rss_kb("VmHWM:") / 1024, worst_p95,
      *std::max_element(appear.begin(), appear.end()));
  server.stop();
  serving.join();
  if (temporary) std::filesystem::remove_all(std::filesystem::path(db).parent_path());
  return 0;
}
