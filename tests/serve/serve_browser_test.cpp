// `slamtune serve` in a real browser (headless Chromium): a study runs in the background on
// fake_slam through the CLI, `slamtune serve` reads it, and the pages are loaded as a person
// would: the study's name and counts are in the DOM, the counts grow while the page is open
// without a reload (live.js), the screenshot is not blank, a run's page has its top view; and
// a <script> stored in a failure cause shows as text and does not run. The screenshot stays in
// the test's folder (printed) for a person to look at.
#include <cairo.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "serve/html_views.hpp"
#include "serve_fixture.hpp"
#include "storage/storage.hpp"

namespace slamtune::serve {
namespace {

using testing::per_test_dir;
using testing::read_all;

const std::filesystem::path kChromium = "/usr/bin/chromium";
const std::string kBin = std::string(SLAMTUNE_BINARY_DIR) + "/bin/";

// A program started in the background with its output in a file; stopped (SIGTERM, then
// SIGKILL after 5 s) when this goes out of scope.
class Background {
 public:
  Background(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Background() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 50; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  bool alive() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = -1;
};

// Headless chromium with a fresh profile, bounded in time; returns its exit status.
int chromium(const std::filesystem::path& dir, const std::string& arguments,
             const std::filesystem::path& output) {
  static int profile = 0;
  const auto profile_dir = dir / ("chromium-profile-" + std::to_string(profile++));
  const std::string command =
      "timeout 90 " + kChromium.string() +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --user-data-dir=" +
      profile_dir.string() + " " + arguments + " > " + output.string() + " 2>> " +
      (dir / "chromium.log").string();
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The number in attribute `name`="N" of the first element with id `id` in a DOM dump, or -1.
long attribute_of(const std::string& dom, const std::string& id, const std::string& name) {
  const std::regex pattern("<[^>]*id=\"" + id + "\"[^>]*>");
  std::smatch element;
  if (!std::regex_search(dom, element, pattern)) return -1;
  const std::regex attribute(name + "=\"([0-9]+)\"");
  std::smatch value;
  const std::string tag = element.str();
  if (!std::regex_search(tag, value, attribute)) return -1;
  return std::stol(value[1].str());
}

// How many different colours a PNG has (sampled on a grid): a blank page has one or two.
std::size_t colours_in(const std::filesystem::path& png) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(png.c_str());
  std::set<std::uint32_t> colours;
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(surface);
    const int width = cairo_image_surface_get_width(surface);
    const int height = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    for (int y = 0; y < height; y += 3) {
      for (int x = 0; x < width; x += 3) {
        colours.insert(*reinterpret_cast<const std::uint32_t*>(data + y * stride + x * 4));
      }
    }
  }
  cairo_surface_destroy(surface);
  return colours.size();
}

int run_cli(const std::string& arguments) {
  const int status = std::system((kBin + "slamtune " + arguments + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class ServeBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kChromium)) {
      GTEST_SKIP() << kChromium << " not found: scripts/install-deps.sh installs chromium";
    }
    for (const char* program : {"slamtune", "slamtune-full", "fake_slam"}) {
      ASSERT_TRUE(std::filesystem::exists(kBin + program)) << "build " << program << " first";
    }
    dir = per_test_dir("browser");
  }
  void TearDown() override {
    if (!dir.empty()) std::filesystem::remove_all(dir);
  }
  std::filesystem::path dir;
};

TEST_F(ServeBrowser, PagesShowARunningStudyAndFollowItWithoutAReload) {
  int seed = 31;
  for (const char* name : {"train", "test-a"}) {
    ASSERT_EQ(run_cli("synth --preset small --frames 10 --quiet --seed " + std::to_string(seed++) +
                      " --out " + (dir / name).string()),
              0);
  }
  // Each run spins 250 ms: the study would last about 2 min, longer than it is watched (it is
  // stopped at the end of the test, as Ctrl-C would).
  const auto db = dir / "live.db";
  std::ofstream(dir / "study.yaml")
      << "study: browser-live\nseed: 4\nworkers: 1\nstorage: sqlite:" << db.string()
      << "\ntarget:\n  kind: command\n  executable: " << kBin << "fake_slam"
      << R"(
  command: ["{executable}", --truth, "{sequence}/poses.txt", --first, "{first_frame}",
            --frames, "{param:frames}", --output, "{output}", --seed, "{seed}",
            --noise, "{param:noise}", --mode, spin, --cpu-ms, "250"]
  timeout: 20s
  parameters:
    - {name: noise, type: float, default: 0.2, min: 0}
    - {name: frames, type: int, default: 10, min: 1}
sequences:
  train: train
  test-a: test-a
space:
  noise: {type: float, min: 0.001, max: 0.25, log: true}
steps:
  - baseline: {sequences: [train], repeats: 3}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 400},
            parameters: space}
)";
  const std::string study_file = (dir / "study.yaml").string();
  Background study(
      {kBin + "slamtune", "study", "run", study_file, "--quiet", "--work", (dir / "runs").string()},
      dir / "study.log");
  // Until the study has stored a finished run.
  std::int64_t stored = 0;
  for (int i = 0; i < 300 && stored == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      auto storage = storage::open_storage_read_only("sqlite:" + db.string());
      if (const auto info = storage->find_study("browser-live")) {
        stored = storage->counts(info->id).runs_by_state[storage::RunState::finished];
      }
    } catch (const std::exception&) {  // not created yet
    }
  }
  ASSERT_GT(stored, 0) << "the study stored no run in 30 s:\n" << read_all(dir / "study.log");

  Background serve({kBin + "slamtune", "serve", study_file, "--port", "0"}, dir / "serve.log");
  std::string url;
  for (int i = 0; i < 150 && url.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::smatch found;
    const auto log = read_all(dir / "serve.log");
    if (std::regex_search(log, found, std::regex("serve: (http://127\\.0\\.0\\.1:[0-9]+)"))) {
      url = found[1].str();
    }
  }
  ASSERT_FALSE(url.empty()) << "slamtune serve did not start within 15 s:\n"
                            << read_all(dir / "serve.log");
  const int port = std::stoi(url.substr(url.rfind(':') + 1));
  httplib::Client client("127.0.0.1", port);
  const auto api = client.Get("/api/studies/browser-live");
  ASSERT_TRUE(api && api->status == 200) << read_all(dir / "serve.log");
  const auto finished_before = nlohmann::json::parse(api->body)["runs"]["finished"].get<long>();
  ASSERT_TRUE(study.alive()) << "the study ended before the page was opened; make it longer";

  // The studies page: the study by name, with its counts.
  ASSERT_EQ(chromium(dir, "--virtual-time-budget=1000 --dump-dom " + url + "/", dir / "index.html"),
            0)
      << read_all(dir / "chromium.log");
  const auto index = read_all(dir / "index.html");
  EXPECT_NE(index.find("data-name=\"browser-live\""), std::string::npos) << index;
  EXPECT_NE(index.find("<td class=\"runs-finished\">"), std::string::npos) << index;

  // The study page, open for a while (the virtual time budget lets live.js poll; each long
  // poll holds virtual time until the study changes): its counts grow, through live updates.
  const auto shot = dir / "study-1300x1400.png";
  ASSERT_EQ(chromium(dir,
                     "--window-size=1300,1400 --virtual-time-budget=4000 --screenshot=" +
                         shot.string() + " --dump-dom " + url + "/studies/browser-live",
                     dir / "study.html"),
            0)
      << read_all(dir / "chromium.log");
  const auto page = read_all(dir / "study.html");
  EXPECT_NE(page.find("<h1>study browser-live</h1>"), std::string::npos);
  const long refreshes = attribute_of(page, "page", "data-live-refreshes");
  const long finished_after = attribute_of(page, "study-counts", "data-finished");
  EXPECT_GE(refreshes, 1) << "live.js never updated the page";
  EXPECT_GT(finished_after, finished_before) << "the page's counts did not grow";
  EXPECT_GT(attribute_of(page, "trials-count", "data-total"), 0);
  EXPECT_NE(page.find("Convergence"), std::string::npos);
  EXPECT_GT(colours_in(shot), 20u) << "blank screenshot: " << shot;

  // A baseline trial's page: its runs with outcome and a top view against ground truth.
  ASSERT_EQ(
      chromium(dir, "--dump-dom " + url + "/studies/browser-live/trials/0", dir / "trial.html"), 0);
  const auto trial = read_all(dir / "trial.html");
  EXPECT_NE(trial.find("<td class=\"text outcome\">ok</td>"), std::string::npos);
  EXPECT_TRUE(std::regex_search(trial, std::regex("<figure class=\"top-view\">\\s*<svg")))
      << "no top view on the trial page";
  EXPECT_NE(trial.find("Top view of train"), std::string::npos);
  std::cout << "live updates: " << refreshes << ", finished " << finished_before << " -> "
            << finished_after << "; screenshot " << shot.string() << "\n";
}

TEST_F(ServeBrowser, AScriptStoredInAFailureCauseShowsAsTextAndDoesNotRun) {
  const auto db = dir / "xss.db";
  const std::string payload = "<script>document.title='pwned';alert('pwned')</script>";
  {
    auto storage = storage::open_storage("sqlite:" + db.string());
    const auto study = storage->open_study("xss").id;
    const auto worker = storage->register_worker(study).id;
    const auto trial = storage->add_trial(study, {"train", Config{{"p", payload}}, "", {}});
    const storage::RunSpec spec{"seq", "/nowhere", 0, 10, 1, 1.0, 0};
    storage->enqueue_runs(trial.id, std::span(&spec, 1));
    const auto run = storage->claim_run(study, worker);
    storage::RunResultRecord result;
    result.outcome = target::Outcome::crashed;
    result.cause = "exit 3: " + payload;
    result.stderr_tail = "<img src=x onerror=\"document.title='pwned'\">" + payload;
    storage->finish_run(run->id, worker, result);
  }
  ServeOptions options;
  options.storage = "sqlite:" + db.string();
  testing::RunningServer server(options);
  for (const std::string path : {"/studies/xss", "/studies/xss/trials/0"}) {
    const auto dom = dir / "xss-dom.html";
    // Scripts in the page run while it loads: the DOM after loading tells whether one did.
    ASSERT_EQ(chromium(dir, "--dump-dom " + server.url() + path, dom), 0)
        << read_all(dir / "chromium.log");
    const auto text = read_all(dom);
    EXPECT_EQ(text.find("pwned</title>"), std::string::npos) << path << ": the script ran";
    EXPECT_EQ(text.find("<script>document.title"), std::string::npos) << path;
    EXPECT_EQ(text.find("<img src=\"x\""), std::string::npos) << path;
    EXPECT_NE(text.find("&lt;script&gt;document.title='pwned';alert('pwned')&lt;/script&gt;"),
              std::string::npos)
        << path << ": the text is not shown";
  }
}

}  // namespace
}  // namespace slamtune::serve
