// A study's ASL sequence with rectify_alpha, run as a user runs it: the real stvo of every
// baseline run rectifies with the study file's alpha (its stats give the rectified focal length
// stvo --rectify-alpha A gives by itself), and the study's runs pair with the ground truth by
// the file's ground_truth keys.
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

class AslStudy : public CliTest {
 protected:
  double rectified_fx(const std::filesystem::path& stats) const {
    return nlohmann::json::parse(read_file(stats)).at("calibration").at("fx").get<double>();
  }
  // The focal length stvo rectifies `asl` to with --rectify-alpha `alpha` by itself.
  double stvo_fx(const std::string& alpha) const {
    const auto out =
        shell(program("stvo") + "--sequence asl --frames 0:2 --quiet --rectify-alpha " + alpha +
                  " --output est" + alpha + ".txt --stats s" + alpha + ".json",
              dir);
    EXPECT_EQ(out.exit_code, 0) << out.text;
    return rectified_fx(dir / ("s" + alpha + ".json"));
  }
};

TEST_F(AslStudy, EveryRunOfTheStudyRectifiesWithItsAlpha) {
  if (!std::filesystem::exists(kBin / "stvo")) GTEST_SKIP() << "no stvo";
  const auto synth = slamtune(
      "synth --layout euroc --preset small --camera-model radtan --frames 12 --quiet --seed 3 "
      "--out asl");
  ASSERT_EQ(synth.exit_code, 0) << synth.text;
  write_file(dir / "study.yaml",
             "study: asl\ntarget: {kind: stvo, timeout: 60s}\nsequences:\n"
             "  mh: {path: asl, frames: \"1:12\", rectify_alpha: 0.5,\n"
             "       ground_truth: {offset: 0.0, max_diff: 0.001}}\n"
             "steps:\n  - baseline: {sequences: [mh], repeats: 2}\n");
  const auto out = slamtune("study run study.yaml");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  EXPECT_TRUE(out.has("[baseline] mh: 2 runs, 0 failed")) << out.text;
  const double half = stvo_fx("0.5");
  EXPECT_GT(std::abs(half - stvo_fx("0")), 1.0);  // the alpha changes the rectification
  for (const char* run : {"run-1", "run-2"})
    EXPECT_DOUBLE_EQ(rectified_fx(dir / "asl-runs" / run / "stats.json"), half) << run;

  // The frames 2.5 ms off the 200 Hz truth, within 1 ms: no run can be scored, and the study
  // says which keys pair them.
  write_file(
      dir / "study.yaml",
      "study: late\ntarget: {kind: stvo, timeout: 60s}\nsequences:\n"
      "  mh: {path: asl, frames: \"1:12\", ground_truth: {offset: 0.0025, max_diff: 0.001}}\n"
      "steps:\n  - baseline: {sequences: [mh], repeats: 1}\n");
  const auto late = slamtune("study run study.yaml");
  EXPECT_NE(late.exit_code, 0) << late.text;
  EXPECT_TRUE(late.has("no frame of sequence 'mh' has a ground-truth pose within 0.001 s"))
      << late.text;
}

}  // namespace
}  // namespace slamtune::cli_test
