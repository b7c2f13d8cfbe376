// The plain lines a worker's log gets per run: counted without a total when the queue grows
// (a worker), with one when it is known (a drain of what is queued), and a refused result
// said, not silent.
#include "exec/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace slamtune::exec {
namespace {

std::string printed(const std::function<void(Progress&)>& what, std::int64_t total) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::tmpfile(), std::fclose);
  {
    Progress progress(false, total, file.get());
    what(progress);
    progress.finish();
  }
  std::rewind(file.get());
  std::string out;
  for (int c; (c = std::fgetc(file.get())) != EOF;) out += static_cast<char>(c);
  return out;
}

storage::RunRecord a_run(storage::RunId id) {
  storage::RunRecord run;
  run.id = id;
  run.spec.sequence = "seq";
  return run;
}

TEST(Progress, AWorkersLinesCountWithoutATotal) {
  storage::RunResultRecord ok;
  ok.outcome = target::Outcome::ok;
  const auto out = printed(
      [&](Progress& p) {
        p.run_finished(a_run(7), ok);
        p.run_finished(a_run(8), ok);
      },
      Progress::kUnknownTotal);
  EXPECT_NE(out.find("slamtune: run 1 id=7 seq"), std::string::npos) << out;
  EXPECT_NE(out.find("slamtune: run 2 id=8 seq"), std::string::npos) << out;
  EXPECT_EQ(out.find('/'), std::string::npos) << out;
  const auto known = printed([&](Progress& p) { p.run_finished(a_run(7), ok); }, 3);
  EXPECT_NE(known.find("slamtune: run 1/3 id=7"), std::string::npos) << known;
}

TEST(Progress, ARefusedResultIsSaid) {
  storage::RunResultRecord ok;
  ok.outcome = target::Outcome::ok;
  const auto out = printed([&](Progress& p) { p.run_refused(a_run(5), ok); }, 2);
  EXPECT_NE(out.find("run id=5 seq"), std::string::npos) << out;
  EXPECT_NE(out.find("result refused"), std::string::npos) << out;
}

}  // namespace
}  // namespace slamtune::exec
