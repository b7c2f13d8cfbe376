// The rule of a target file's `executable:` (docs/usage/run.md): with a '/' it is relative to
// the target file's folder, whatever the current folder; a bare name is a program on PATH. A
// program that cannot start is bad input before any run (exit 2), never a stored "crashed" run.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

class TargetExecutable : public CliTest {
 protected:
  // cmd/fake.sh starts fake_slam; cmd/t.yaml names it as `executable`.
  void write_target(const std::string& executable) const {
    write_file(dir / "cmd" / "fake.sh",
               std::string("#!/bin/sh\nexec ") + program("fake_slam") + "\"$@\"\n");
    std::filesystem::permissions(dir / "cmd" / "fake.sh", std::filesystem::perms::owner_all);
    write_file(dir / "cmd" / "t.yaml", fake_target(executable));
  }
};

TEST_F(TargetExecutable, APathIsRelativeToTheTargetFileEvenWhenTheTargetIsGivenRelative) {
  sequence();
  write_target("./fake.sh");
  const auto out = slamtune("run --target cmd/t.yaml --sequence seq --repeats 2 --jobs 1");
  EXPECT_EQ(out.exit_code, 0) << out.text;
  EXPECT_TRUE(out.has("runs      2 finished: ok 2")) << out.text;
}

TEST_F(TargetExecutable, ABareNameIsLookedUpOnPathAndItsAbsenceIsBadInputBeforeAnyRun) {
  sequence();
  write_target("fake.sh");
  const auto out = slamtune("run --target cmd/t.yaml --sequence seq --storage sqlite:runs.db");
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_TRUE(
      out.has("slamtune: error: cmd/t.yaml:2: executable 'fake.sh' is not a program on "
              "PATH"))
      << out.text;
  EXPECT_TRUE(out.has("write ./fake.sh")) << out.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs.db")) << "a run was stored";

  const auto on_path = shell(std::string("PATH=\"$PWD/cmd:$PATH\" ") + program("slamtune") +
                                 "run --target cmd/t.yaml --sequence seq --jobs 1",
                             dir);
  EXPECT_EQ(on_path.exit_code, 0) << on_path.text;
}

TEST_F(TargetExecutable, AMissingProgramStopsAStudyBeforeItsBaseline) {
  sequence();
  write_target("./missing.sh");
  write_file(dir / "study.yaml", R"(study: s
target: cmd/t.yaml
sequences: {train: seq}
space:
  noise: {type: float, min: 0.01, max: 0.2}
steps:
  - baseline: {sequences: [train], repeats: 2}
)");
  const auto out = slamtune("study run study.yaml");
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_TRUE(out.has("cmd/t.yaml:2: executable '" + (dir / "cmd" / "missing.sh").string() +
                      "' does not exist"))
      << out.text;
  EXPECT_FALSE(out.has("[baseline]")) << out.text;
}

}  // namespace
}  // namespace slamtune::cli_test
