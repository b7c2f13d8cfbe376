// Verbs end to end through the slamtune executable of this build: rates and spearman on the
// thesis's own tables, and a whole study with a validate step on a command target (fake_slam)
// through a pipe, as a log file or a Slurm job's output sees it. Skipped when the executables
// have not been built.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "storage/storage.hpp"

namespace {

const std::string kSlamtune = std::string(SLAMTUNE_BINARY_DIR) + "/bin/slamtune";
const std::string kData = SLAMTUNE_METHOD_TEST_DATA;

struct Output {
  int exit_code = -1;
  std::string text;
};

Output run(const std::string& arguments) {
  Output out;
  const std::string command = kSlamtune + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

class CliVerbs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSlamtune)) GTEST_SKIP() << "no " << kSlamtune;
  }
};

TEST_F(CliVerbs, SpearmanJsonGivesTheThesisRho) {
  const auto out = run("spearman --json " + kData + "/thesis_table32.csv");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto j = nlohmann::json::parse(out.text);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_NEAR(j[0]["rho"].get<double>(), 0.2181818, 1e-7);
  EXPECT_EQ(j[0]["significant"].get<bool>(), false);
  EXPECT_EQ(j[0]["p_method"].get<std::string>(), "t");
}

TEST_F(CliVerbs, RatesJsonGivesTheThesisGenerations) {
  const auto out = run("rates --json --default " + kData + "/thesis_default_ci.csv --candidates " +
                       kData + "/thesis_generations.csv");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto j = nlohmann::json::parse(out.text);
  const auto& configs = j["configs"];
  ASSERT_EQ(configs.size(), 3u);
  const double expected[3][4] = {{50, 20, 30, 0}, {50, 0, 50, 0}, {40, 0, 40, 20}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(configs[i]["optimal"].get<double>(), expected[i][0]);
    EXPECT_DOUBLE_EQ(configs[i]["proximal"].get<double>(), expected[i][1]);
    EXPECT_DOUBLE_EQ(configs[i]["under_performing"].get<double>(), expected[i][2]);
    EXPECT_DOUBLE_EQ(configs[i]["failure"].get<double>(), expected[i][3]);
  }
  EXPECT_TRUE(configs[2]["sequences"][1]["error_reduction"].is_null());
}

// `slamtune` sets glibc's huge-page tunable for slamtune-full only (lean_main.cpp): the SLAM
// program a run starts sees the environment the user gave, a GLIBC_TUNABLES of theirs included.
TEST_F(CliVerbs, TheSlamProgramInheritsTheUsersEnvironmentNotTheLaunchersTunables) {
  const auto dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "method" / "env";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto synth = run("synth --preset small --frames 4 --quiet --out " + (dir / "seq").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.text;
  const auto env_file = dir / "env.txt";
  std::ofstream(dir / "target.yaml") << "kind: command\nexecutable: /bin/sh\ncommand: [/bin/sh, "
                                        "-c, \"env > "
                                     << env_file.string() << "\"]\n";
  const auto environment_of_the_run = [&](const std::string& prefix) {
    std::filesystem::remove(env_file);
    const std::string command = prefix + kSlamtune + " run --target " +
                                (dir / "target.yaml").string() + " --sequence " +
                                (dir / "seq").string() + " --frames 0:4 > /dev/null 2>&1";
    (void)std::system(command.c_str());  // the run fails (no trajectory); its env is written
    std::ifstream in(env_file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const auto plain = environment_of_the_run("env -u GLIBC_TUNABLES ");
  ASSERT_NE(plain.find("PATH="), std::string::npos) << "the run wrote no environment";
  EXPECT_EQ(plain.find("GLIBC_TUNABLES"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("SLAMTUNE_SET_GLIBC_TUNABLES"), std::string::npos) << plain;
  const auto users = environment_of_the_run("GLIBC_TUNABLES=glibc.malloc.check=0 ");
  EXPECT_NE(users.find("GLIBC_TUNABLES=glibc.malloc.check=0\n"), std::string::npos) << users;
}

TEST_F(CliVerbs, BadCsvExitsTwoNamingFileAndLine) {
  const auto out = run("rates --default " + kData + "/thesis_generations.csv --candidates " +
                       kData + "/thesis_generations.csv");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.text.find("thesis_generations.csv:2:"), std::string::npos) << out.text;
}

// `importance` on a study whose train step has no trial yet, or naming a step it does not have:
// exit 2 and a message that says what to do.
TEST_F(CliVerbs, ImportanceWithoutEnoughTrialsOrWithAnUnknownStepExitsTwo) {
  const auto dir =
      std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "method" / "cli-importance";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "study.yaml") << R"(study: not-run
target: {kind: stvo}
sequences:
  train: train
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 50}}
)";
  // An empty study in its storage, as `study run` leaves one before the first trial ends.
  slamtune::storage::open_storage("sqlite:" + (dir / "not-run.db").string())->open_study("not-run");
  const std::string study = (dir / "study.yaml").string();
  const auto unknown = run("importance " + study + " --step ga");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.text;
  EXPECT_NE(
      unknown.text.find("--step: 'ga' is not a train step of " + study + "; its train steps: rs"),
      std::string::npos)
      << unknown.text;
  const auto empty = run("importance " + study + " --json");
  EXPECT_EQ(empty.exit_code, 2) << empty.text;
  EXPECT_NE(empty.text.find(study + ":8: train step 'rs' has 0 finished full-fidelity trials; "
                                    "importance needs at least 10"),
            std::string::npos)
      << empty.text;
}

// The lines of `text`, and the index of the first one containing `needle` (npos if none).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t first_line(const std::vector<std::string>& lines, const std::string& needle) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find(needle) != std::string::npos) return i;
  return std::string::npos;
}

std::size_t last_line(const std::vector<std::string>& lines, const std::string& needle) {
  std::size_t found = std::string::npos;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find(needle) != std::string::npos) found = i;
  return found;
}

class CliStudy : public CliVerbs {
 protected:
  void SetUp() override {
    CliVerbs::SetUp();
    if (IsSkipped()) return;
    const std::string fake = std::string(SLAMTUNE_BINARY_DIR) + "/bin/fake_slam";
    if (!std::filesystem::exists(fake)) GTEST_SKIP() << "no " << fake;
    // A folder per test: ctest runs the tests of this fixture in parallel.
    dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "method" /
          (std::string("cli-study-") +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    int seed = 21;
    // Five validation sequences: the sequence is the race's unit, and one candidate on one
    // look needs 2^-5 < 0.05.
    for (const char* name : {"train", "val-a", "val-b", "val-c", "val-d", "val-e", "test-a"}) {
      const auto out = run("synth --preset small --frames 10 --quiet --seed " +
                           std::to_string(seed++) + " --out " + (dir / name).string());
      ASSERT_EQ(out.exit_code, 0) << out.text;
    }
    // The only way into fake_slam is its argv; every parameter has its default in the listing.
    std::ofstream(dir / "study.yaml") << "study: cli\nseed: 4\nworkers: 2\n"
                                      << "target:\n  kind: command\n  executable: " << fake << R"(
  command: ["{executable}", --truth, "{sequence}/poses.txt", --first, "{first_frame}",
            --frames, "{param:frames}", --output, "{output}", --seed, "{seed}",
            --noise, "{param:noise}"]
  timeout: 20s
  parameters:
    - {name: noise, type: float, default: 0.2, min: 0}
    - {name: frames, type: int, default: 10, min: 1}
sequences:
  train: train
  val-a: val-a
  val-b: val-b
  val-c: val-c
  val-d: val-d
  val-e: val-e
  test-a: test-a
space:
  noise: {type: float, min: 0.001, max: 0.25, log: true}
steps:
  - baseline: {sequences: [train, test-a], repeats: 4}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 4},
            parameters: space}
  - select: {top: 1, fallback: best}
  - validate: {sequences: [val-a, val-b, val-c, val-d, val-e], candidates: 1, repeats: 5}
  - test: {name: test-full, sequences: [test-a], repeats: 4}
)";
  }
  std::filesystem::path dir;
};

// Step lines are flushed as they happen: through a pipe (stdout block-buffered) the
// [baseline] line comes before the first run line and run lines follow the [validate] line.
TEST_F(CliStudy, StepLinesArriveInOrderThroughAPipeAndRecommendAnswers) {
  const std::string study = (dir / "study.yaml").string();
  const auto out = run("study run " + study + " --work " + (dir / "runs").string());
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto lines = lines_of(out.text);
  const auto baseline = first_line(lines, "[baseline] starting");
  const auto first_run = first_line(lines, "slamtune: run ");
  const auto validate = first_line(lines, "[validate] starting");
  ASSERT_NE(baseline, std::string::npos) << out.text;
  ASSERT_NE(validate, std::string::npos) << out.text;
  EXPECT_LT(baseline, first_run) << out.text;
  EXPECT_GT(last_line(lines, "slamtune: run "), validate) << out.text;
  EXPECT_LT(first_line(lines, "[baseline] train: 4 runs, 0 failed"),
            first_line(lines, "[rs] starting"));

  // noise 0.001..0.25 (log) against the default 0.2: the best of 4 trained configs is far better.
  const auto answer = run("recommend " + study + " --json --write " + (dir / "best.yaml").string());
  ASSERT_EQ(answer.exit_code, 0) << answer.text;
  const auto json_start = answer.text.find('{');
  ASSERT_NE(json_start, std::string::npos) << answer.text;
  const auto j = nlohmann::json::parse(
      answer.text.substr(json_start, answer.text.rfind('}') - json_start + 1));
  EXPECT_EQ(j["recommendation"], "config") << answer.text;
  ASSERT_EQ(j["test"].size(), 1u);
  EXPECT_EQ(j["test"][0]["sequence"], "test-a");
  EXPECT_GT(j["test"][0]["error_reduction_percent"].get<double>(), 50.0);
  EXPECT_EQ(j["test"][0]["verdict"], "better");
  std::ifstream written(dir / "best.yaml");
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_NE(text.str().find("noise"), std::string::npos) << text.str();

  // The report opens with the answer and the held-out evidence: the test sequence's ground
  // truth against the default's and the recommended config's estimates, in a row of figures.
  const auto report = run("report " + study + " --out " + (dir / "report").string());
  ASSERT_EQ(report.exit_code, 0) << report.text;
  std::ifstream page_file(dir / "report" / "index.html");
  std::stringstream page_text;
  page_text << page_file.rdbuf();
  const std::string page = page_text.str();
  const auto first = page.find("<h2>Recommendation</h2>");
  ASSERT_NE(first, std::string::npos);
  const std::string section = page.substr(first, page.find("<h2>", first + 4) - first);
  EXPECT_NE(section.find("Recommendation: use "), std::string::npos) << section;
  EXPECT_NE(section.find("<div class=\"figure-row\">"), std::string::npos) << section;
  EXPECT_NE(section.find("Held-out test sequence test-a: ground truth, the default and the "
                         "recommended config"),
            std::string::npos)
      << section;
  EXPECT_NE(section.find("<svg"), std::string::npos);
  // Drawn once: the later trajectories section would repeat it.
  EXPECT_EQ(page.find("<h2>Trajectories</h2>"), std::string::npos);
}

// A target that ignores the seed (here fake_slam without --seed: every run is a copy) is
// deterministic: the baseline, the race and the test step run 2 repeats per config and
// sequence, not the 4 or 5 asked for; study status and recommend say so, and the held-out error
// reduction is exact, with no p-value.
TEST_F(CliStudy, ADeterministicTargetRunsNoCopiesAndSaysSo) {
  std::ifstream in(dir / "study.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string study_text = text.str();
  const std::string seed_option = R"(--output, "{output}", --seed, "{seed}",)";
  ASSERT_NE(study_text.find(seed_option), std::string::npos);
  study_text.replace(study_text.find(seed_option), seed_option.size(), R"(--output, "{output}",)");
  study_text.replace(study_text.find("study: cli"), 10, "study: cli-deterministic");
  const auto study = (dir / "deterministic.yaml").string();
  std::ofstream(study) << study_text;
  const auto out = run("study run " + study + " --work " + (dir / "runs-d").string());
  ASSERT_EQ(out.exit_code, 0) << out.text;
  EXPECT_NE(out.text.find("[baseline] 2 of 2 (config, sequence) pairs gave bit-identical "
                          "trajectories in their first two repeats"),
            std::string::npos)
      << out.text;
  EXPECT_NE(out.text.find("[validate] the target is deterministic"), std::string::npos) << out.text;
  const auto storage = slamtune::storage::open_storage_read_only(
      "sqlite:" + (dir / "cli-deterministic.db").string());
  const auto info = storage->find_study("cli-deterministic");
  ASSERT_TRUE(info);
  // baseline 2 sequences x 2, training 4, the race (default + 1) x 5 sequences x 2, test 1 x 2.
  EXPECT_EQ(storage->counts(info->id).runs(), 4 + 4 + 20 + 2);
  const auto status = run("study status " + study);
  ASSERT_EQ(status.exit_code, 0) << status.text;
  EXPECT_NE(status.text.find("baseline: deterministic on 2 of 2 (config, sequence) pairs"),
            std::string::npos)
      << status.text;
  EXPECT_NE(status.text.find("validate: the target is deterministic"), std::string::npos)
      << status.text;
  const auto answer = run("recommend " + study + " --json");
  ASSERT_EQ(answer.exit_code, 0) << answer.text;
  const auto j = nlohmann::json::parse(answer.text.substr(
      answer.text.find('{'), answer.text.rfind('}') - answer.text.find('{') + 1));
  EXPECT_EQ(j["recommendation"], "config") << answer.text;
  EXPECT_TRUE(j["deterministic"].get<bool>()) << answer.text;
  ASSERT_EQ(j["test"].size(), 1u);
  EXPECT_TRUE(j["test"][0]["deterministic"].get<bool>());
  EXPECT_TRUE(j["test"][0]["p_value"].is_null());
  EXPECT_EQ(j["test"][0]["pairs"], 1);
  EXPECT_GT(j["test"][0]["error_reduction_percent"].get<double>(), 50.0);
  EXPECT_EQ(j["test"][0]["verdict"], "better");
}

}  // namespace
