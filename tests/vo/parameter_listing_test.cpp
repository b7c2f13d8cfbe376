// stvo's --print-params --json is what a tuner builds its search space from: core's listing
// reader must accept it exactly as stvo prints it.
#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <variant>

#include "core/parameter_listing.hpp"
#include "vo/parameters.hpp"

namespace {

TEST(ParameterListing, StvoListingParsesAsATargetListing) {
  const auto listing =
      slamtune::parse_parameter_listing(slamtune::vo::parameters_json(), "stvo --print-params");
  EXPECT_EQ(listing.parameters.size(), slamtune::vo::parameter_specs().size());
  const auto* nfeatures = listing.find("ORBextractor.nFeatures");
  ASSERT_NE(nfeatures, nullptr);
  EXPECT_EQ(std::get<std::int64_t>(nfeatures->default_value), 2000);
  ASSERT_TRUE(nfeatures->min.has_value());
  EXPECT_LT(*nfeatures->min, 2000.0);
  const auto* placebo = listing.find("Debug.placebo");
  EXPECT_NE(placebo, nullptr);
}

}  // namespace
