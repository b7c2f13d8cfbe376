// What the programs print is true and readable where it lands: no terminal control characters
// in a log, no rho where Spearman's is undefined.
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using ProgressText = CliTest;

TEST_F(ProgressText, SpearmanOfTwoPointsIsUndefinedNotZero) {
  write_file(dir / "two.csv", "parameter,value,ATE\na,1,0.5\na,2,0.7\n");
  const auto text = slamtune("spearman two.csv");
  EXPECT_EQ(text.exit_code, 0) << text.text;
  EXPECT_TRUE(text.has("rho undefined: 2 values with an ATE (Spearman needs 3)")) << text.text;
  EXPECT_FALSE(text.has("0.00000")) << text.text;
  const auto json = slamtune("spearman --json two.csv");
  ASSERT_EQ(json.exit_code, 0) << json.text;
  const auto j = nlohmann::json::parse(json.text);
  EXPECT_TRUE(j[0]["rho"].is_null()) << json.text;
  EXPECT_TRUE(j[0]["sign"].is_null()) << json.text;
  // Three rising points have a rho, as before.
  write_file(dir / "three.csv", "parameter,value,ATE\na,1,0.5\na,2,0.7\na,3,0.9\n");
  const auto three = nlohmann::json::parse(slamtune("spearman --json three.csv").text);
  EXPECT_DOUBLE_EQ(three[0]["rho"].get<double>(), 1.0);
}

TEST_F(ProgressText, SynthWritesNoCarriageReturnsIntoALog) {
  const auto out =
      // In a subshell, so that the log gets stderr, not the fixture's 2>&1.
      shell(std::string("(") + program("slamtune") +
                "synth --preset small --frames 20 --out seq 2> synth.log)",
            dir);
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const std::string log = read_file(dir / "synth.log");
  EXPECT_EQ(log.find('\r'), std::string::npos) << log;
  EXPECT_NE(log.find("slamtune synth: frame 20/20\n"), std::string::npos) << log;
}

// The train step's log line and the report give the same run time, each saying what it is
// (summed over the runs; the log adds the time with runs in parallel, which a budget counts).
TEST_F(ProgressText, TheTrainLineAndTheReportNameTheSameRunTime) {
  sequence();
  write_file(dir / "t.yaml",
             std::string("kind: command\nexecutable: ") + (kBin / "fake_slam").string() +
                 "\ncommand: [\"{executable}\", --truth, \"{sequence}/poses.txt\", --first, "
                 "\"{first_frame}\", --frames, \"10\", --output, \"{output}\", --mode, spin, "
                 "--cpu-ms, \"700\", --noise, \"{param:noise}\"]\ntimeout: 20s\nparameters:\n"
                 "  - {name: noise, type: float, default: 0.1, min: 0}\n");
  write_file(dir / "study.yaml",
             "study: s\nworkers: 2\ntarget: t.yaml\nsequences: {a: seq}\nspace:\n"
             "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
             "  - baseline: {sequences: [a], repeats: 2}\n"
             "  - train: {name: rs, sequences: [a], optimizer: {kind: random}, budget: {runs: 4},\n"
             "            parameters: space}\n");
  const auto out = slamtune("study run study.yaml");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto at = out.text.find("[rs] finished: 4 trials, 4 runs, ");
  ASSERT_NE(at, std::string::npos) << out.text;
  const std::string line = out.text.substr(at, out.text.find('\n', at) - at);
  const auto seconds_at = line.find("4 runs, ") + 8;
  const std::string summed = line.substr(seconds_at, line.find(' ', seconds_at) - seconds_at);
  EXPECT_GE(std::stod(summed), 2.0) << line;
  EXPECT_NE(line.find(summed + " s of run time summed over the runs ("), std::string::npos) << line;
  EXPECT_NE(line.find("with 2 in parallel, as the time budget counts it)"), std::string::npos)
      << line;
  const auto report = slamtune("report study.yaml --out report");
  ASSERT_EQ(report.exit_code, 0) << report.text;
  const std::string html = read_file(dir / "report" / "index.html");
  EXPECT_NE(html.find("4 trials, 4 runs, " + summed + " s of run time summed over the runs"),
            std::string::npos)
      << line;
}

}  // namespace
}  // namespace slamtune::cli_test
