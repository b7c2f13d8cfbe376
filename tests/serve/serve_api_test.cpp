// The HTTP API of `slamtune serve` on a study written through Storage, whose every number is
// known: the answers, the 400s and 404s, the files a run may show and those it may not, the
// escaping of stored text, the token, and that the server never writes to storage.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "serve/html_views.hpp"
#include "serve/serve_options.hpp"
#include "serve_fixture.hpp"
#include "storage/storage.hpp"

namespace slamtune::serve {
namespace {

using testing::per_test_dir;
using testing::read_all;
using testing::RunningServer;
using Json = nlohmann::json;

constexpr const char* kScript = "<script>document.title='pwned'</script>";

// Study "api": 5 train trials (objectives 5, 4, 3, 2 and none), one ok run each but the last,
// which crashed with a cause holding a script; run files in a workdir, one of them a link out.
struct ApiStudy {
  std::filesystem::path dir, db, workdir;
  storage::RunId ok_run = 0, crashed_run = 0;
  storage::StudyId study = 0;
};

ApiStudy make_api_study(const std::filesystem::path& dir) {
  ApiStudy a;
  a.dir = dir;
  a.db = dir / "api.db";
  a.workdir = dir / "runs" / "run-1";
  std::filesystem::create_directories(a.workdir);
  std::ofstream(a.workdir / "stderr.log") << "line one\n" << kScript << "\n";
  std::ofstream(a.workdir / "trajectory.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n";
  std::ofstream(a.workdir / "unlisted.txt") << "not named by storage\n";
  std::filesystem::create_symlink("/etc/passwd", a.workdir / "escape.txt");

  auto storage = storage::open_storage("sqlite:" + a.db.string());
  a.study = storage->open_study("api").id;
  storage->open_study(std::string("<i>odd</i>") + kScript);
  const auto worker = storage->register_worker(a.study).id;
  for (int i = 0; i < 5; ++i) {
    const auto trial =
        storage->add_trial(a.study, {"train", Config{{"noise", 0.1 * (i + 1)}}, "", {}});
    const storage::RunSpec spec{"seq", "/nowhere/seq", 0, 10, 3, 1.0, 0};
    storage->enqueue_runs(trial.id, std::span(&spec, 1));
    const auto run = storage->claim_run(a.study, worker);
    storage::RunResultRecord result;
    result.workdir = a.workdir.string();
    result.stderr_log = (a.workdir / "stderr.log").string();
    result.trajectory = (a.workdir / "trajectory.txt").string();
    result.stdout_log = (a.workdir / "escape.txt").string();  // named, but leads out
    result.wall_seconds = 1.5;
    result.cpu_seconds = 1.25;
    result.peak_rss_kb = 2048;
    if (i < 4) {
      result.outcome = target::Outcome::ok;
      result.metrics = {{"ate_rmse", 5.0 - i}};
      storage->finish_run(run->id, worker, result);
      storage->set_trial_state(trial.id, storage::TrialState::complete, 5.0 - i);
      a.ok_run = run->id;
    } else {
      result.outcome = target::Outcome::crashed;
      result.cause = std::string("exit 3 ") + kScript;
      result.stderr_tail = kScript;
      storage->finish_run(run->id, worker, result);
      storage->set_trial_state(trial.id, storage::TrialState::failed);
      a.crashed_run = run->id;
    }
  }
  return a;
}

class ServeApi : public ::testing::Test {
 protected:
  void SetUp() override {
    study = make_api_study(per_test_dir("api"));
    ServeOptions options;
    options.storage = "sqlite:" + study.db.string();
    server = std::make_unique<RunningServer>(options);
  }
  void TearDown() override {
    server.reset();
    std::filesystem::remove_all(study.dir);
  }
  Json json(const std::string& path) {
    const auto answer = server->get(path);
    EXPECT_EQ(answer.status, 200) << path << ": " << answer.body;
    return Json::parse(answer.body);
  }
  ApiStudy study;
  std::unique_ptr<RunningServer> server;
};

TEST_F(ServeApi, StudiesTrialsAndRunsAnswerWithTheStoredNumbers) {
  const auto studies = json("/api/studies");
  ASSERT_EQ(studies.size(), 2u);
  EXPECT_EQ(studies[0]["name"], "api");
  EXPECT_EQ(studies[0]["trials"], 5);
  EXPECT_EQ(studies[0]["runs"]["finished"], 5);
  EXPECT_EQ(studies[0]["runs"]["failed"], 1);
  EXPECT_EQ(studies[0]["runs"]["queued"], 0);
  EXPECT_DOUBLE_EQ(studies[0]["best_objective"].get<double>(), 2.0);
  ASSERT_EQ(studies[0]["steps"].size(), 1u);
  EXPECT_EQ(studies[0]["steps"][0]["step"], "train");
  EXPECT_DOUBLE_EQ(studies[0]["steps"][0]["progress"].get<double>(), 1.0);

  const auto detail = json("/api/studies/api");
  EXPECT_EQ(detail["outcomes"]["ok"], 4);
  EXPECT_EQ(detail["outcomes"]["crashed"], 1);
  ASSERT_EQ(detail["failure_causes"].size(), 1u);
  EXPECT_EQ(detail["failure_causes"][0]["cause"], std::string("exit 3 ") + kScript);
  ASSERT_EQ(detail["workers"].size(), 1u);
  // Not lost; its batch job is named, as in `study status`.
  EXPECT_EQ(detail["workers"][0]["lost"], false);
  EXPECT_EQ(detail["workers"][0]["job"], "");
  EXPECT_FALSE(detail["token"].get<std::string>().empty());

  const auto page = json("/api/studies/api/trials?sort=objective&order=asc&offset=1&limit=2");
  EXPECT_EQ(page["total"], 5);
  ASSERT_EQ(page["rows"].size(), 2u);
  EXPECT_DOUBLE_EQ(page["rows"][0]["objective"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(page["rows"][1]["objective"].get<double>(), 4.0);
  EXPECT_EQ(page["rows"][0]["finished"], 1);
  const auto failed = json("/api/studies/api/trials?state=failed");
  ASSERT_EQ(failed["total"], 1);
  EXPECT_EQ(failed["rows"][0]["number"], 4);

  const auto trial = json("/api/studies/api/trials/4");
  ASSERT_EQ(trial["runs"].size(), 1u);
  EXPECT_EQ(trial["runs"][0]["result"]["outcome"], "crashed");

  const auto run = json("/api/runs/" + std::to_string(study.ok_run));
  EXPECT_EQ(run["result"]["outcome"], "ok");
  EXPECT_DOUBLE_EQ(run["result"]["ate_rmse"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(run["result"]["cpu_seconds"].get<double>(), 1.25);
  EXPECT_EQ(run["result"]["peak_rss_kb"], 2048);
  // Only the files inside the workdir are offered: not the stdout log that links out.
  ASSERT_EQ(run["files"].size(), 2u);
  EXPECT_EQ(run["files"][0]["role"], "stderr");
  EXPECT_EQ(run["files"][0]["path"], "stderr.log");
}

TEST_F(ServeApi, MalformedRequestsGet400AndTheServerGoesOn) {
  for (const char* path :
       {"/api/studies/api/trials?limit=0", "/api/studies/api/trials?limit=abc",
        "/api/studies/api/trials?limit=1001", "/api/studies/api/trials?sort=bogus",
        "/api/studies/api/trials?offset=-1", "/api/studies/api/trials?order=up",
        "/api/studies/api/trials?state=done", "/api/studies/api/trials?limit=1&limit=2",
        "/api/runs/abc", "/api/runs/99999999999999999999", "/api/studies/api/trials/x",
        "/api/studies/api/token?wait=-5", "/studies/api?offset=1e3", "/studies/api/trials"}) {
    const auto answer = server->get(path);
    EXPECT_EQ(answer.status, 400) << path << ": " << answer.body;
  }
  // A request line that is not HTTP, straight on the socket.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(server->port()));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  const std::string garbage = "GARBAGE \x01\x02 nonsense\r\n\r\n";
  ASSERT_EQ(::send(fd, garbage.data(), garbage.size(), 0), static_cast<ssize_t>(garbage.size()));
  char reply[64] = {};
  const auto got = ::recv(fd, reply, sizeof(reply) - 1, 0);
  ::close(fd);
  ASSERT_GT(got, 0);
  EXPECT_EQ(std::string(reply).substr(0, 12), "HTTP/1.1 400") << reply;
  EXPECT_EQ(server->get("/api/studies").status, 200);  // still serving
}

TEST_F(ServeApi, UnknownStudiesTrialsAndRunsGet404) {
  EXPECT_EQ(server->get("/api/studies/nope").status, 404);
  EXPECT_EQ(server->get("/studies/nope").status, 404);
  EXPECT_EQ(server->get("/api/studies/api/trials/999").status, 404);
  EXPECT_EQ(server->get("/api/runs/12345").status, 404);
  EXPECT_EQ(server->get("/nothing/here").status, 404);
  const auto answer = server->get("/api/runs/12345");
  EXPECT_EQ(Json::parse(answer.body)["error"], "no run 12345");
}

TEST_F(ServeApi, OnlyTheFilesStorageNamesInsideTheWorkdirAreServed) {
  const std::string run = "/runs/" + std::to_string(study.ok_run) + "/files/";
  const auto log = server->get(run + "stderr.log");
  ASSERT_EQ(log.status, 200);
  EXPECT_EQ(log.body, std::string("line one\n") + kScript + "\n");
  EXPECT_EQ(testing::header(log.headers, "Content-Type"), "text/plain; charset=utf-8");
  EXPECT_EQ(server->get(run + "trajectory.txt").status, 200);
  for (const std::string path :
       {"../../etc/passwd", "..%2F..%2F..%2F..%2Fetc%2Fpasswd", "%2e%2e/%2e%2e/etc/passwd",
        "escape.txt", "unlisted.txt", "/etc/passwd", "%2Fetc%2Fpasswd", "./stderr.log/..",
        "stderr.log%00", "..", "%2e%2e%2f%2e%2e%2fapi.db"}) {
    const auto answer = server->get(run + path);
    EXPECT_EQ(answer.status, 404) << path << ": " << answer.body.substr(0, 200);
    EXPECT_EQ(answer.body.find("root:"), std::string::npos) << path;
  }
}

TEST_F(ServeApi, StoredTextShowsAsTextOnEveryPage) {
  const std::string pages[] = {"/", "/studies/api", "/studies/api/trials/4",
                               "/studies/" + url_encode(std::string("<i>odd</i>") + kScript)};
  for (const auto& path : pages) {
    const auto answer = server->get(path);
    ASSERT_EQ(answer.status, 200) << path;
    EXPECT_EQ(answer.body.find("<script>document"), std::string::npos) << path;
    EXPECT_EQ(answer.body.find("<i>odd"), std::string::npos) << path;
    // Our own script is the only one, and the policy forbids any inline one.
    EXPECT_NE(testing::header(answer.headers, "Content-Security-Policy").find("script-src 'self'"),
              std::string::npos);
  }
  EXPECT_NE(server->get("/studies/api").body.find("exit 3 &lt;script&gt;document.title="),
            std::string::npos);
  EXPECT_NE(server->get("/studies/api/trials/4").body.find("&lt;script&gt;document.title="),
            std::string::npos);
  EXPECT_NE(server->get("/").body.find("&lt;i&gt;odd&lt;/i&gt;"), std::string::npos);
}

TEST_F(ServeApi, AFinishedRunIsSeenWithinTwoSecondsAndNothingIsWritten) {
  const auto size = std::filesystem::file_size(study.db);
  const auto mtime = std::filesystem::last_write_time(study.db);
  const auto before = json("/api/studies/api/token")["token"].get<std::string>();
  // A writer stores a new run while a page long-polls for a change.
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto storage = storage::open_storage("sqlite:" + study.db.string());
    const auto trial = storage->add_trial(study.study, {"train", Config{{"noise", 9.0}}, "", {}});
    const storage::RunSpec spec{"seq", "/nowhere/seq", 0, 10, 3, 1.0, 0};
    storage->enqueue_runs(trial.id, std::span(&spec, 1));
    const auto worker = storage->register_worker(study.study).id;
    const auto run = storage->claim_run(study.study, worker);
    storage::RunResultRecord result;
    result.outcome = target::Outcome::ok;
    result.metrics = {{"ate_rmse", 1.0}};
    storage->finish_run(run->id, worker, result);
  });
  const auto asked = std::chrono::steady_clock::now();
  const auto changed =
      json("/api/studies/api/token?since=" + url_encode(before) + "&wait=10000")["token"];
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  writer.join();
  EXPECT_NE(changed.get<std::string>(), before);
  EXPECT_LT(waited, 2.0);
  // The writer may be between its steps when the token first moves; it is done now.
  EXPECT_EQ(json("/api/studies/api")["runs"]["finished"], 6);
  EXPECT_EQ(json("/api/studies/api/trials?limit=1&sort=number&order=desc")["rows"][0]["finished"],
            1);

  // Reading wrote nothing: the writer's commits are what changed the file; read again and
  // nothing moves.
  const auto size_after = std::filesystem::file_size(study.db);
  const auto mtime_after = std::filesystem::last_write_time(study.db);
  for (const char* path : {"/", "/studies/api", "/api/studies", "/studies/api/trials/2",
                           "/api/studies/api/trials?sort=finished_at"}) {
    EXPECT_EQ(server->get(path).status, 200) << path;
  }
  EXPECT_EQ(std::filesystem::file_size(study.db), size_after);
  EXPECT_EQ(std::filesystem::last_write_time(study.db), mtime_after);
  (void)size;
  (void)mtime;
}

TEST(ServeToken, EveryRequestNeedsTheTokenWhenOneIsSet) {
  const slamtune::testing::TempDir scratch;  // removed with what it holds at the end
  const auto study = make_api_study(scratch.path());
  ServeOptions options;
  options.storage = "sqlite:" + study.db.string();
  options.token = "s3cret-token";
  RunningServer server(options);
  EXPECT_EQ(server.get("/api/studies").status, 401);
  EXPECT_EQ(server.get("/").status, 401);
  EXPECT_EQ(server.get("/runs/1/files/stderr.log").status, 401);
  EXPECT_EQ(server.get("/api/studies", {{"Authorization", "Bearer wrong-token!"}}).status, 401);
  EXPECT_EQ(server.get("/api/studies", {{"Authorization", "Bearer s3cret-token"}}).status, 200);
  EXPECT_EQ(server.get("/api/studies", {{"X-Slamtune-Token", "s3cret-token"}}).status, 200);
  EXPECT_EQ(server.get("/api/studies", {{"Cookie", "a=b; slamtune_token=s3cret-token"}}).status,
            200);
  EXPECT_EQ(server.get("/api/studies", {{"Cookie", "slamtune_token=s3cret-tokeN"}}).status, 401);
  const auto first_visit = server.get("/?token=s3cret-token");
  EXPECT_EQ(first_visit.status, 200);
  EXPECT_NE(testing::header(first_visit.headers, "Set-Cookie").find("slamtune_token=s3cret-token"),
            std::string::npos);
}

TEST(ServeOptionsCheck, BadOptionsAreRefusedWithTheOptionNamed) {
  const auto refused = [](ServeOptions options, const std::string& words) {
    try {
      check_serve_options(options);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted; expected: " << words;
  };
  ServeOptions none;
  none.storage.clear();
  refused(none, "give a study file");
  ServeOptions port;
  port.storage = "sqlite:x.db";
  port.port = 70000;
  refused(port, "--port");
  ServeOptions open_host;
  open_host.storage = "sqlite:x.db";
  open_host.host = "0.0.0.0";
  refused(open_host, "give --token");
  open_host.token = "short";
  refused(open_host, "at least 8");
  open_host.token = "good-token-1";
  EXPECT_NO_THROW(check_serve_options(open_host));
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));

  // A storage that is not there, and a study file whose storage holds no such study.
  ServeOptions missing;
  missing.storage = "sqlite:/nonexistent/dir/study.db";
  EXPECT_THROW(DashboardServer{missing}, InputError);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent/dir"));
}

}  // namespace
}  // namespace slamtune::serve
