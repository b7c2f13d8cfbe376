// The query of a trial page (serve/request_parsing): a value the answer shows must be UTF-8
// text, or the JSON of the answer cannot hold it (`?step=` with bytes 0x9B 0x89 was an internal
// error, 500, found by the serve_request fuzz harness:
// tests/fuzz/corpus/serve_request/regression-step-not-utf8.http).
#include "serve/request_parsing.hpp"

#include <gtest/gtest.h>

namespace slamtune::serve {
namespace {

std::string refusal(const std::multimap<std::string, std::string>& params) {
  try {
    parse_trial_query(params);
  } catch (const BadRequest& e) {
    return e.what();
  }
  return "";
}

TEST(TrialQuery, AStepOrSearchTextThatIsNotUtf8IsABadRequestNamingIt) {
  EXPECT_EQ(refusal({{"step",
                      "tr\x9b\x89"
                      "c"}}),
            "'step' is not UTF-8 text (percent-encode its bytes as UTF-8)");
  EXPECT_EQ(refusal({{"q", "a\xc0\xaf"}}),  // an overlong '/'
            "'q' is not UTF-8 text (percent-encode its bytes as UTF-8)");
  EXPECT_EQ(refusal({{"q", "\xed\xa0\x80"}}),
            "'q' is not UTF-8 text (percent-encode its bytes as UTF-8)");
  EXPECT_EQ(refusal({{"q", "\xe2\x82"}}),
            "'q' is not UTF-8 text (percent-encode its bytes as UTF-8)");
}

TEST(TrialQuery, Utf8TextIsTakenAsItIs) {
  const auto query =
      parse_trial_query({{"step", "train-\xc3\xa9t\xc3\xa9"}, {"q", "\xf0\x9f\x98\x80"}});
  EXPECT_EQ(query.step, "train-\xc3\xa9t\xc3\xa9");
  EXPECT_EQ(query.config_contains, "\xf0\x9f\x98\x80");
}

}  // namespace
}  // namespace slamtune::serve
