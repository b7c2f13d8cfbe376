// The front page counts a step's runs as the study page and the API do: finished out of the
// runs the step will have, not out of those stored so far.
#include <gtest/gtest.h>

#include "serve/html_views.hpp"

namespace slamtune::serve {
namespace {

TEST(FrontPage, ARunningStepCountsOutOfItsPlannedRuns) {
  const Json studies = Json::array({Json{
      {"name", "s"},
      {"trials", 6},
      {"runs", {{"finished", 5}, {"queued", 0}, {"running", 1}, {"failed", 0}}},
      {"best_objective", nullptr},
      {"answer", "-"},
      {"last_activity_at", 0.0},
      {"steps",
       Json::array(
           {Json{{"step", "rs"}, {"finished", 5}, {"runs", 6}, {"planned_runs", 8}},
            Json{{"step", "other"}, {"finished", 2}, {"runs", 3}, {"planned_runs", nullptr}}})}}});
  const std::string page = studies_body(studies);
  EXPECT_NE(page.find("rs 5/8"), std::string::npos) << page;
  EXPECT_NE(page.find("other 2/3"), std::string::npos) << page;
}

}  // namespace
}  // namespace slamtune::serve
