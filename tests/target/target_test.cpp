#include "target/target.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>

#include "core/input_error.hpp"
#include "fixture.hpp"
#include "target/run_scoring.hpp"

namespace slamtune::target {
namespace {

using slamtune::testing::make_sequence;
using slamtune::testing::program;
using slamtune::testing::TempDir;

// A command target around fake_slam; `mode` and more go through {param:...}.
TargetSpec fake_spec(const SequenceRef& sequence) {
  TargetSpec spec;
  spec.kind = TargetKind::command;
  spec.source = "fake.yaml";
  spec.executable = program("fake_slam").string();
  spec.command = {"{executable}",
                  "--mode",
                  "{param:mode}",
                  "--truth",
                  sequence.ground_truth->string(),
                  "--first",
                  "{first_frame}",
                  "--frames",
                  "{param:frames}",
                  "--output",
                  "{output}",
                  "--seed",
                  "{seed}",
                  "--noise",
                  "{param:noise}"};
  spec.timeout = std::chrono::seconds(20);
  spec.kill_grace = std::chrono::milliseconds(200);
  spec.memory_limit_bytes = 128u << 20;
  return spec;
}

Config mode(const std::string& name, std::int64_t frames = 20, double noise = 0.05) {
  return Config{{"mode", name}, {"frames", frames}, {"noise", noise}};
}

class TargetRuns : public ::testing::Test {
 protected:
  TempDir dir;
  SequenceRef sequence = make_sequence(dir.path(), 20);
  GroundTruthCache truths;

  RunResult run(const Target& target, const Config& config, const std::string& name,
                std::uint64_t seed = 1) {
    RunOptions options;
    options.seed = seed;
    options.workdir = dir / ("runs/" + name);
    RunResult result = target.run(config, sequence, options);
    score_run(result, sequence, truths);
    return result;
  }
};

TEST_F(TargetRuns, EveryFailureKindIsClassifiedAndTheNextRunStillWorks) {
  const auto target = make_target(fake_spec(sequence));
  struct Case {
    std::string mode;
    Outcome outcome;
  };
  const std::vector<Case> cases{{"segv", Outcome::crashed},
                                {"hang", Outcome::timeout},
                                {"garbage", Outcome::invalid_trajectory},
                                {"nan", Outcome::invalid_trajectory},
                                {"memory", Outcome::crashed},
                                {"silent", Outcome::no_trajectory},
                                {"short", Outcome::incomplete},
                                {"good", Outcome::ok}};
  // Hanging is found out by a short timeout; the others get a generous one on a busy machine.
  TargetSpec quick = fake_spec(sequence);
  quick.timeout = std::chrono::milliseconds(500);
  const auto quick_target = make_target(quick);
  for (const auto& c : cases) {
    Config config = mode(c.mode);
    const RunResult result = run(c.mode == "hang" ? *quick_target : *target, config, c.mode);
    EXPECT_EQ(result.outcome, c.outcome) << c.mode << ": " << result.cause;
    if (c.outcome != Outcome::ok) {
      EXPECT_FALSE(result.metrics.contains("ate_rmse")) << c.mode;  // never a number
      EXPECT_FALSE(result.cause.empty()) << c.mode;
      EXPECT_TRUE(std::filesystem::exists(result.stderr_log)) << c.mode;
    }
  }
  const auto crashed = run(*target, mode("segv"), "segv2");
  EXPECT_EQ(crashed.signal, SIGSEGV);
  EXPECT_NE(crashed.cause.find("SIGSEGV"), std::string::npos);
  EXPECT_NE(crashed.stderr_tail.find("about to crash"), std::string::npos);
  const auto memory = run(*target, mode("memory"), "memory2");
  EXPECT_NE(memory.cause.find("memory limit"), std::string::npos) << memory.cause;
  const auto exit_code = run(
      *target, Config{{"mode", std::string("exit")}, {"frames", std::int64_t{1}}, {"noise", 0.0}},
      "exit");
  EXPECT_EQ(exit_code.outcome, Outcome::crashed);
  EXPECT_EQ(exit_code.exit_code, 1);
}

TEST_F(TargetRuns, OkRunIsScoredAgainstGroundTruth) {
  const auto target = make_target(fake_spec(sequence));
  const RunResult exact = run(*target, mode("good", 20, 0.0), "exact");
  ASSERT_EQ(exact.outcome, Outcome::ok) << exact.cause;
  EXPECT_NEAR(exact.metrics["ate_rmse"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(exact.metrics["frames_tracked"], 20);
  const RunResult noisy = run(*target, mode("good", 20, 0.2), "noisy");
  ASSERT_EQ(noisy.outcome, Outcome::ok);
  const double ate = noisy.metrics["ate_rmse"].get<double>();
  EXPECT_GT(ate, 0.1);  // about 0.2*sqrt(3) before alignment absorbs some of it
  EXPECT_LT(ate, 0.6);
  // Another seed, another trajectory.
  const RunResult other = run(*target, mode("good", 20, 0.2), "noisy2", 99);
  EXPECT_NE(other.metrics["ate_rmse"].get<double>(), ate);
  // More poses than frames: invalid.
  sequence.end_frame = 15;  // the run covers 15 frames, the program writes 20 poses
  sequence.times.resize(15);
  const RunResult too_many = run(*target, mode("good", 20, 0.0), "many");
  EXPECT_EQ(too_many.outcome, Outcome::invalid_trajectory);
}

TEST_F(TargetRuns, ShellInjectionValueArrivesAsOneLiteralArgument) {
  TargetSpec spec = fake_spec(sequence);
  spec.command.push_back("--args-out");
  spec.command.push_back("{workdir}/args");
  spec.command.push_back("--label");
  spec.command.push_back("{param:label}");
  const auto target = make_target(spec);
  Config config = mode("good");
  config["label"] = std::string("1; rm -rf ~");
  const RunResult result = run(*target, config, "inject");
  EXPECT_EQ(result.outcome, Outcome::ok) << result.cause;
  std::ifstream in(result.workdir / "args", std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find(std::string("--label\0001; rm -rf ~\000", 20)), std::string::npos);
}

TEST_F(TargetRuns, ParameterWithoutAWayInIsAnInputError) {
  const auto target = make_target(fake_spec(sequence));
  Config config = mode("good");
  config["unknown"] = std::int64_t{3};
  EXPECT_THROW(run(*target, config, "x"), InputError);
}

// A target whose only way in is its argv: every tuned parameter is a {param:NAME} and the
// target file lists each with a default. The default config (empty, as the baseline runs it)
// takes the listing's defaults; a config's own value wins over the default.
TEST_F(TargetRuns, ArgvParametersFallBackOnTheListingsDefaults) {
  const std::string yaml = fmt::format(
      "kind: command\n"
      "executable: {}\n"
      "command: [\"{{executable}}\", --mode, \"{{param:mode}}\", --truth, {}, --first,\n"
      "          \"{{first_frame}}\", --frames, \"{{param:frames}}\", --output, \"{{output}}\",\n"
      "          --seed, \"{{seed}}\", --noise, \"{{param:noise}}\"]\n"
      "timeout: 20s\n"
      "parameters:\n"
      "  - {{name: mode, type: categorical, default: good, choices: [good, short]}}\n"
      "  - {{name: frames, type: int, default: 20, min: 1}}\n"
      "  - {{name: noise, type: float, default: 0.2, min: 0}}\n",
      program("fake_slam").string(), sequence.ground_truth->string());
  const auto target = make_target(parse_target_spec(yaml, "argv-only.yaml", dir.path()));
  const RunResult by_default = run(*target, Config{}, "defaults");
  ASSERT_EQ(by_default.outcome, Outcome::ok) << by_default.cause;
  EXPECT_EQ(by_default.metrics["frames_tracked"], 20);
  EXPECT_GT(by_default.metrics["ate_rmse"].get<double>(), 0.1);  // noise 0.2 from the listing
  const RunResult exact = run(*target, Config{{"noise", 0.0}}, "exact");
  ASSERT_EQ(exact.outcome, Outcome::ok) << exact.cause;
  EXPECT_NEAR(exact.metrics["ate_rmse"].get<double>(), 0.0, 1e-6);
  const RunResult shorter = run(*target, Config{{"frames", std::int64_t{5}}}, "short");
  EXPECT_EQ(shorter.outcome, Outcome::incomplete) << shorter.cause;
}

TEST_F(TargetRuns, StvoAdapterWritesParamsAndReadsStats) {
  TargetSpec spec = parse_target_spec("kind: stvo\nexecutable: " + program("fake_stvo").string() +
                                          "\nparameters_from: [--print-params, --json]\n",
                                      "stvo.yaml", dir.path());
  ASSERT_TRUE(spec.parameters.has_value());
  EXPECT_EQ(spec.parameters->parameters.size(), 5u);
  EXPECT_NE(spec.parameters->find("noise"), nullptr);
  const auto target = make_target(spec);
  sequence = make_sequence(dir.path(), 30, 5, 25, "seq30");
  const RunResult ok = run(*target, {{"noise", 0.0}}, "stvo-ok", 42);
  ASSERT_EQ(ok.outcome, Outcome::ok) << ok.cause << ok.stderr_tail;
  EXPECT_NEAR(ok.metrics["ate_rmse"].get<double>(), 0.0, 1e-6);  // frames 5..24 matched
  EXPECT_EQ(ok.target_stats["frames"], 20);
  EXPECT_EQ(ok.target_stats["seed"], 42);
  const RunResult lost = run(*target, {{"lose_after", std::int64_t{5}}}, "stvo-lost");
  EXPECT_EQ(lost.outcome, Outcome::incomplete);
  EXPECT_EQ(lost.frames_tracked, 5u);
  const RunResult lost_late = run(*target, {{"lose_after", std::int64_t{19}}}, "stvo-lost-late");
  EXPECT_EQ(lost_late.outcome, Outcome::incomplete);  // exit 3 is lost even above the fraction
  // A pose for every frame, but the stats say half were only predicted.
  const RunResult predicted = run(*target, {{"fail_frames", std::int64_t{10}}}, "stvo-predicted");
  EXPECT_EQ(predicted.outcome, Outcome::incomplete) << predicted.cause;
  EXPECT_EQ(predicted.frames_tracked, 10u);
  const RunResult bad = run(*target, {{"no_such_param", std::int64_t{1}}}, "stvo-bad");
  EXPECT_EQ(bad.outcome, Outcome::crashed);
  EXPECT_EQ(bad.exit_code, 2);
  const RunResult crash = run(*target, {{"crash", true}}, "stvo-crash");
  EXPECT_EQ(crash.signal, SIGSEGV);
}

TEST_F(TargetRuns, OrbSlam2PresetHonoursStereoKittiContract) {
  const auto settings = dir / "KITTI04-12.yaml";
  std::ofstream(settings) << "%YAML:1.0\n\n# ORB Parameters\nORBextractor.nFeatures: 2000\n"
                             "ORBextractor.iniThFAST: 12\nORBextractor.minThFAST: 7\n"
                             "Viewer.PointSize:2\n";
  std::ofstream(dir / "ORBvoc.txt") << "vocabulary";
  const std::string yaml = "kind: orbslam2\nexecutable: " + program("fake_stereo_kitti").string() +
                           "\nvocabulary: ORBvoc.txt\nsettings: {template: KITTI04-12.yaml}\n"
                           "min_tracked_fraction: 0.9\nenvironment: {FAKE_ORB_TRUTH: " +
                           (dir / "seq40").string() + "}\n";
  const auto target = make_target(parse_target_spec(yaml, "orb.yaml", dir.path()));
  sequence = make_sequence(dir.path(), 40, 10, 30, "seq40");

  const RunResult ok = run(*target, {{"ORBextractor.iniThFAST", std::int64_t{12}}}, "orb-ok");
  ASSERT_EQ(ok.outcome, Outcome::ok) << ok.cause << ok.stderr_tail;
  EXPECT_EQ(ok.trajectory_file.filename(), "CameraTrajectory.txt");
  EXPECT_EQ(ok.frames_tracked, 20u);
  // The view holds exactly the range, numbered from 0, linked to the original frames.
  EXPECT_TRUE(std::filesystem::is_symlink(ok.workdir / "sequence/image_0/000019.png"));
  EXPECT_FALSE(std::filesystem::exists(ok.workdir / "sequence/image_0/000020.png"));
  EXPECT_EQ(std::filesystem::read_symlink(ok.workdir / "sequence/image_1/000000.png").filename(),
            "000010.png");
  // Settings: only the tuned key changed, the rest (and the quirk) kept.
  EXPECT_EQ(read_text_file(ok.workdir / "settings.yaml"),
            "%YAML:1.0\n\n# ORB Parameters\nORBextractor.nFeatures: 2000\n"
            "ORBextractor.iniThFAST: 12\nORBextractor.minThFAST: 7\nViewer.PointSize:2\n");
  const double good_ate = ok.metrics["ate_rmse"].get<double>();
  EXPECT_LT(good_ate, 0.05);

  const RunResult worse = run(*target, {{"ORBextractor.iniThFAST", std::int64_t{30}}}, "orb-30");
  ASSERT_EQ(worse.outcome, Outcome::ok);
  EXPECT_GT(worse.metrics["ate_rmse"].get<double>(), good_ate);

  // Lost half-way: CameraTrajectory.txt is shorter than the sequence.
  const RunResult lost = run(*target, {{"ORBextractor.iniThFAST", std::int64_t{48}}}, "orb-lost");
  EXPECT_EQ(lost.outcome, Outcome::incomplete);
  EXPECT_EQ(lost.frames_tracked, 10u);
}

TEST(TargetSpec, ErrorsNameFileAndLine) {
  try {
    parse_target_spec("kind: command\nexecutable: x\ncommand: [\"{executable}\", \"{confg}\"]\n",
                      "t.yaml", ".");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(std::string(e.what()).find("{confg}"), std::string::npos);
  }
  EXPECT_THROW(parse_target_spec("kind: slam\n", "t.yaml", "."), InputError);
  EXPECT_THROW(parse_target_spec("kind: command\nexecutable: x\ncommand: [x]\ntimeout: soon\n",
                                 "t.yaml", "."),
               InputError);
  EXPECT_THROW(parse_target_spec("kind: orbslam2\nexecutable: x\n", "t.yaml", "."), InputError);
  EXPECT_THROW(
      parse_target_spec("kind: command\nexecutable: x\ncommand: [x]\ntypo: 1\n", "t.yaml", "."),
      InputError);
  const auto spec = parse_target_spec(
      "kind: command\nexecutable: bin/x\ncommand: [\"{executable}\"]\ntimeout: 2m\n"
      "memory_limit: 512MiB\nparameters:\n  - {name: a, type: int, default: 3, min: 1, max: 9}\n",
      "t.yaml", "/base");
  EXPECT_EQ(spec.executable, "/base/bin/x");
  EXPECT_EQ(spec.timeout, std::chrono::minutes(2));
  EXPECT_EQ(spec.memory_limit_bytes, 512u << 20);
  ASSERT_TRUE(spec.parameters.has_value());
  EXPECT_EQ(std::get<std::int64_t>(spec.parameters->find("a")->default_value), 3);
}

TEST(CommandTemplate, ExpandsPlaceholdersInsideArguments) {
  CommandContext context;
  context.executable = "slam";
  context.first_frame = 10;
  context.end_frame = 30;
  context.seed = 7;
  const Config params{{"th", std::int64_t{20}}};
  context.parameters = &params;
  const auto argv = expand_command({"{executable}", "--range={first_frame}-{last_frame}",
                                    "{frames}", "s{seed}", "{{x}}", "--th={param:th}"},
                                   context, "t");
  EXPECT_EQ(argv,
            (std::vector<std::string>{"slam", "--range=10-29", "10:30", "s7", "{x}", "--th=20"}));
  EXPECT_THROW(expand_command({"{param:nope}"}, context, "t"), InputError);
}

// A list where a name belongs (here a parameter's key) is an InputError naming its line; it ended
// slamtune with yaml-cpp's uncaught bad conversion (found by the target-file fuzz harness).
TEST(TargetSpecInput, AListWhereANameBelongsIsAnErrorNamingItsLine) {
  try {
    parse_target_spec(
        "kind: command\nexecutable: /bin/true\ncommand: [\"{executable}\"]\nparameters:\n"
        "  - {name: a, type: float, default: 1}\n  - {[a, b]: 1}\n",
        "t.yaml", "/tmp");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "t.yaml");
    EXPECT_EQ(e.line(), 6u);
    EXPECT_NE(std::string(e.what()).find("a key must be a name, not a list or mapping"),
              std::string::npos)
        << e.what();
  }
}

// A size or a duration too large for its integer is refused; the size's conversion was
// undefined behaviour (found by the target-file fuzz harness under UBSan).
TEST(TargetSpecInput, SizesAndDurationsTooLargeForTheirIntegersAreRefused) {
  EXPECT_THROW(parse_byte_size("2.5e101GiB", "t.yaml", 3), InputError);
  EXPECT_THROW(parse_duration("1e300s", "t.yaml", 3), InputError);
  EXPECT_EQ(parse_byte_size("2GiB", "t.yaml", 3), 2147483648u);
  EXPECT_EQ(parse_duration("2m", "t.yaml", 3), std::chrono::minutes(2));
}

}  // namespace
}  // namespace slamtune::target
