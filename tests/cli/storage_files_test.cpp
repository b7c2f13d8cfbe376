// What the verbs leave on disk: reading verbs (status, export) create no storage, and `run`
// with its in-memory default leaves no temporary folder behind unless a failed run's logs are
// there to read (and then it says where).
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using StorageFiles = CliTest;

TEST_F(StorageFiles, ReadingVerbsRefuseAStorageThatDoesNotExistAndCreateNone) {
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
  write_file(dir / "study.yaml",
             "study: s\ntarget: t.yaml\nsequences: {a: seq}\nspace:\n"
             "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
             "  - baseline: {sequences: [a], repeats: 2}\n");
  const auto status = slamtune("study status study.yaml --storage sqlite:missing.db");
  EXPECT_EQ(status.exit_code, 2) << status.text;
  EXPECT_TRUE(status.has("missing.db: no such SQLite storage file")) << status.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.db"));
  const auto exported = slamtune("export study.yaml --format csv --out out");
  EXPECT_EQ(exported.exit_code, 2) << exported.text;
  EXPECT_TRUE(exported.has("s.db: no such SQLite storage file")) << exported.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "s.db"));
}

TEST_F(StorageFiles, RunRemovesItsTemporaryWorkdirsUnlessARunFailed) {
  sequence();
  std::filesystem::create_directories(dir / "tmp");
  write_file(dir / "good.yaml", fake_target((kBin / "fake_slam").string()));
  write_file(dir / "bad.yaml", fake_target((kBin / "fake_slam").string(), "segv"));
  const auto left = [&] {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "tmp"))
      n += entry.path().filename().string().starts_with("slamtune-run-") ? 1 : 0;
    return n;
  };
  const std::string slamtune_in_tmp = std::string("TMPDIR=\"$PWD/tmp\" ") + program("slamtune");
  const auto good =
      shell(slamtune_in_tmp + "run --target good.yaml --sequence seq --repeats 2", dir);
  EXPECT_EQ(good.exit_code, 0) << good.text;
  EXPECT_EQ(left(), 0u) << "a temporary folder was left behind";
  const auto bad = shell(slamtune_in_tmp + "run --target bad.yaml --sequence seq --repeats 2", dir);
  EXPECT_EQ(bad.exit_code, 1) << bad.text;
  EXPECT_EQ(left(), 1u);
  EXPECT_TRUE(
      bad.has("their workdirs and logs are kept in " + (dir / "tmp").string() + "/slamtune-run-"))
      << bad.text;
}

}  // namespace
}  // namespace slamtune::cli_test
