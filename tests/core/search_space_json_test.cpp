// A search space survives JSON (what a study stores for the importance analysis): every kind
// of parameter comes back with its type, bounds, log scale, values, default and grid.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/search_space.hpp"

namespace slamtune {
namespace {

TEST(SearchSpaceJson, EveryKindRoundTrips) {
  SearchSpace space;
  space.add(Parameter::thesis("n", ParamType::kInt, ParamValue{std::int64_t{1000}}, 7));
  space.add(Parameter::thesis("f", ParamType::kFloat, ParamValue{2.0}));
  space.add(Parameter::range("r", ParamType::kFloat, 0.001, 0.25, true, ParamValue{0.2}, 5));
  space.add(Parameter::range("k", ParamType::kInt, 1, 9));
  space.add(Parameter::boolean("b", true));
  space.add(Parameter::categorical("mode", {"slow", "fast", "wide"}, "fast"));
  // Through text, as storage keeps it.
  const auto back = search_space_from_json(nlohmann::json::parse(to_json(space).dump()));
  ASSERT_EQ(back.size(), space.size());
  for (std::size_t i = 0; i < space.size(); ++i) {
    const auto& a = space.parameters()[i];
    const auto& b = back.parameters()[i];
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.type(), b.type()) << a.name();
    EXPECT_EQ(a.log(), b.log()) << a.name();
    EXPECT_EQ(a.is_discrete(), b.is_discrete()) << a.name();
    EXPECT_EQ(a.values(), b.values()) << a.name();
    EXPECT_EQ(a.grid_values(), b.grid_values()) << a.name();
    EXPECT_EQ(a.default_value(), b.default_value()) << a.name();
    if (a.is_numeric()) {
      EXPECT_EQ(a.min(), b.min()) << a.name();
      EXPECT_EQ(a.max(), b.max()) << a.name();
    }
  }
  // The categories keep the space's order (not sorted): models rely on it.
  EXPECT_EQ(back.find("mode")->values().front(), ParamValue{std::string("slow")});
}

TEST(SearchSpaceJson, WhatCannotBeRebuiltThrows) {
  EXPECT_THROW(search_space_from_json(nlohmann::json::object()), std::invalid_argument);
  EXPECT_THROW(search_space_from_json(nlohmann::json::parse(R"([{"name": "x"}])")),
               std::invalid_argument);
  EXPECT_THROW(
      search_space_from_json(nlohmann::json::parse(R"([{"name": "x", "type": "complex"}])")),
      std::invalid_argument);
}

}  // namespace
}  // namespace slamtune
