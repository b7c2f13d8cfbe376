#include "core/search_space.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <set>

#include "core/input_error.hpp"
#include "core/parameter_listing.hpp"

namespace slamtune {
namespace {

std::vector<std::int64_t> ints(const std::vector<ParamValue>& values) {
  std::vector<std::int64_t> out;
  for (const auto& v : values) out.push_back(std::get<std::int64_t>(v));
  return out;
}

std::vector<double> doubles(const std::vector<ParamValue>& values) {
  std::vector<double> out;
  for (const auto& v : values) out.push_back(std::get<double>(v));
  return out;
}

TEST(ThesisRule, TwentyOneFloatValuesStepPoint075Lambda) {
  const auto values = doubles(thesis_values(ParamType::kFloat, 1.0));
  ASSERT_EQ(values.size(), 21u);
  EXPECT_EQ(values.front(), 0.5);
  EXPECT_EQ(values.back(), 2.0);
  EXPECT_EQ(values[1], 0.575);  // cleaned decimal, not 0.5750000000000001
  for (std::size_t i = 1; i < values.size(); ++i) {
    EXPECT_NEAR(values[i] - values[i - 1], 0.075, 1e-12);
  }
}

TEST(ThesisRule, IntegersRoundAndDropDuplicates) {
  // lambda = 12 (KITTI04-12.yaml's iniThFAST): 6 + 0.9 i rounded -> the thesis's 6..24.
  EXPECT_EQ(ints(thesis_values(ParamType::kInt, 12)),
            (std::vector<std::int64_t>{6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
                                       22, 23, 24}));
  // lambda = 3: 1.5 + 0.225 i -> 2 (1.5 rounds away from zero), 2, 2, 2, 2, 3, ... 6.
  EXPECT_EQ(ints(thesis_values(ParamType::kInt, 3)), (std::vector<std::int64_t>{2, 3, 4, 5, 6}));
  // lambda = 20: 10 + 1.5 i -> 10, 12 (11.5), 13, 15 (14.5), 16, ...
  const auto twenty = ints(thesis_values(ParamType::kInt, 20));
  EXPECT_EQ(twenty.size(), 21u);
  EXPECT_EQ(twenty[1], 12);
  EXPECT_EQ(twenty[3], 15);
  EXPECT_THROW(thesis_values(ParamType::kInt, 0), std::invalid_argument);
}

TEST(Parameter, RangeSamplesInsideAndLogSpacesGrid) {
  const auto p = Parameter::range("x", ParamType::kFloat, 0.1, 10.0, true, ParamValue{1.0}, 3);
  EXPECT_FALSE(p.is_discrete());
  EXPECT_EQ(doubles(p.grid_values()), (std::vector<double>{0.1, 1.0, 10.0}));
  Rng rng(7);
  int below_one = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto v = p.sample(rng);
    ASSERT_TRUE(p.contains(v));
    below_one += std::get<double>(v) < 1.0;
  }
  // Log-uniform: half the mass below the geometric middle 1.0.
  EXPECT_NEAR(below_one / 2000.0, 0.5, 0.05);
  EXPECT_NEAR(p.to_unit(ParamValue{1.0}), 0.5, 1e-12);
  EXPECT_NEAR(std::get<double>(p.from_unit(0.5)), 1.0, 1e-12);
  EXPECT_FALSE(p.cardinality().has_value());
}

TEST(Parameter, InvalidDefinitionsThrow) {
  EXPECT_THROW(Parameter::range("x", ParamType::kFloat, 2, 1), std::invalid_argument);
  EXPECT_THROW(Parameter::range("x", ParamType::kFloat, 1, 1), std::invalid_argument);
  EXPECT_THROW(Parameter::range("x", ParamType::kFloat, 0, 1, true), std::invalid_argument);
  EXPECT_THROW(Parameter::range("x", ParamType::kFloat, 0, 1, false, ParamValue{2.0}),
               std::invalid_argument);
  EXPECT_THROW(Parameter::values("x", ParamType::kInt, {ParamValue{std::int64_t{1}}, 2.5}),
               std::invalid_argument);
  EXPECT_THROW(Parameter::categorical("x", {"a", "b"}, "c"), std::invalid_argument);
  EXPECT_THROW(Parameter::values("x", ParamType::kInt, {}), std::invalid_argument);
}

TEST(SearchSpace, GridPointsEnumerateTheProductLastFastest) {
  SearchSpace space({Parameter::values("a", ParamType::kInt,
                                       {ParamValue{std::int64_t{1}}, ParamValue{std::int64_t{2}}}),
                     Parameter::boolean("b"), Parameter::categorical("c", {"x", "y", "z"})});
  ASSERT_EQ(space.grid_size(), 12u);
  EXPECT_EQ(space.cardinality(), 12u);
  std::set<std::string> keys;
  for (std::uint64_t i = 0; i < space.grid_size(); ++i) {
    const auto c = space.grid_point(i);
    EXPECT_TRUE(space.contains(c));
    keys.insert(config_key(c));
  }
  EXPECT_EQ(keys.size(), 12u);
  EXPECT_EQ(config_key(space.grid_point(0)), "a=1,b=false,c=x");
  EXPECT_EQ(config_key(space.grid_point(1)), "a=1,b=false,c=y");
  EXPECT_EQ(config_key(space.grid_point(11)), "a=2,b=true,c=z");
  EXPECT_THROW(space.grid_point(12), std::out_of_range);
  EXPECT_EQ(config_key(space.config_at(5)), config_key(space.grid_point(5)));
  EXPECT_THROW(space.add(Parameter::boolean("a")), std::invalid_argument);
  EXPECT_NE(space.check({{"a", std::int64_t{1}}, {"b", true}}), "");
  EXPECT_NE(space.check({{"a", std::int64_t{3}}, {"b", true}, {"c", std::string("x")}}), "");
}

YAML::Node yaml(const char* text) {
  return YAML::Load(text);
}

TEST(SearchSpaceYaml, BuildsEveryKind) {
  const auto space = search_space_from_yaml(yaml(R"(
fast: {rule: thesis, default: 12}
obs: {values: [1, 2, 3]}
X: {type: float, min: 0.1, max: 2, log: true}
n: {type: int, min: 1, max: 9, step: 2}
p: {min: 0.0, max: 1.0, points: 5}
mode: {values: [fast, "12", slow]}
flag: {type: bool, default: true}
)"),
                                            "study.yaml");
  ASSERT_EQ(space.size(), 7u);
  EXPECT_EQ(space.parameters()[0].name(), "fast");
  EXPECT_EQ(space.find("fast")->values().size(), 19u);
  EXPECT_EQ(space.find("obs")->type(), ParamType::kInt);
  EXPECT_EQ(ints(space.find("obs")->values()), (std::vector<std::int64_t>{1, 2, 3}));
  const auto* x = space.find("X");
  EXPECT_FALSE(x->is_discrete());
  EXPECT_TRUE(x->log());
  EXPECT_EQ(x->grid_values().size(), 21u);
  EXPECT_EQ(ints(space.find("n")->values()), (std::vector<std::int64_t>{1, 3, 5, 7, 9}));
  EXPECT_EQ(doubles(space.find("p")->values()), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(space.find("mode")->type(), ParamType::kCategorical);
  EXPECT_EQ(std::get<std::string>(space.find("mode")->values()[1]), "12");
  EXPECT_EQ(space.find("flag")->default_value(), ParamValue{true});
}

// The error must name the file and the line of the offending entry.
void expect_error_at(const char* text, std::size_t line, const std::string& fragment) {
  try {
    search_space_from_yaml(yaml(text), "s.yaml");
    FAIL() << "no error for: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "s.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SearchSpaceYaml, InvalidSpacesNameFileAndLine) {
  expect_error_at("a: {values: [1]}\nb: {type: float, min: 2, max: 1}\n", 2, "empty range");
  expect_error_at("a: {type: float, min: 0, max: 1, default: 3}\n", 1, "outside");
  expect_error_at("a: {values: [1]}\n\nb: {type: complex, min: 0, max: 1}\n", 3, "unknown type");
  expect_error_at("a:\n  min: 0\n  max: 1\n  colour: red\n", 4, "unknown key 'colour'");
  expect_error_at("a: {rule: thesis}\n", 1, "needs a default");
  expect_error_at("a: {rule: fancy, default: 3}\n", 1, "unknown rule");
  expect_error_at("a: {type: float, min: 0.1, max: 1, step: 0.1, log: true}\n", 1, "log");
  expect_error_at("a: 3\n", 1, "expected a mapping");
  expect_error_at("[1, 2]\n", 1, "non-empty mapping");
  expect_error_at("a: {values: [1, 2], min: 0}\n", 1, "cannot be combined");
  expect_error_at("a: {type: float, min: 0, max: 1, log: true}\n", 1, "log-scaled");
}

const char* kListing = R"({"parameters": [
  {"name": "ORBextractor.iniThFAST", "type": "int", "default": 12, "min": 1, "max": 100},
  {"name": "ORBextractor.nLevels", "type": "int", "default": 8, "min": 1, "max": 12},
  {"name": "ReconstructH.minParallax", "type": "float", "default": 1.0},
  {"name": "mode", "type": "categorical", "default": "a", "choices": ["a", "b"]},
  {"name": "useViewer", "type": "bool", "default": false, "description": "GUI"}]})";

TEST(ParameterListing, ParsesAndBuildsThesisSubset) {
  const auto listing = parse_parameter_listing(nlohmann::json::parse(kListing), "stvo");
  ASSERT_EQ(listing.parameters.size(), 5u);
  EXPECT_EQ(listing.find("useViewer")->description, "GUI");
  EXPECT_EQ(parse_parameter_listing(to_json(listing), "x").parameters.size(), 5u);

  const auto space = search_space_from_listing(
      listing, {"ORBextractor.nLevels", "ReconstructH.minParallax", "mode", "useViewer"}, "stvo");
  ASSERT_EQ(space.size(), 4u);
  // lambda 8 -> 4 + 0.6 i rounded, clipped to the target's max 12 (16 is dropped).
  EXPECT_EQ(ints(space.find("ORBextractor.nLevels")->values()),
            (std::vector<std::int64_t>{4, 5, 6, 7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(space.find("ReconstructH.minParallax")->values().size(), 21u);
  EXPECT_EQ(space.find("mode")->values().size(), 2u);
  EXPECT_EQ(space.default_config().at("useViewer"), ParamValue{false});
  EXPECT_THROW(search_space_from_listing(listing, {"nope"}, "stvo"), InputError);
}

TEST(ParameterListing, YamlSpaceOverTheTargetsParameters) {
  const auto listing = parse_parameter_listing(nlohmann::json::parse(kListing), "stvo");
  const auto space = search_space_from_yaml(yaml(R"(
ORBextractor.iniThFAST: {rule: thesis}
ReconstructH.minParallax: {min: 0.5, max: 3}
mode: {}
)"),
                                            "study.yaml", &listing);
  EXPECT_EQ(space.find("ORBextractor.iniThFAST")->values().size(), 19u);
  EXPECT_EQ(space.find("ORBextractor.iniThFAST")->default_value(), ParamValue{std::int64_t{12}});
  EXPECT_FALSE(space.find("ReconstructH.minParallax")->is_discrete());
  EXPECT_EQ(space.find("mode")->values().size(), 2u);
  try {
    search_space_from_yaml(yaml("ORBextractor.iniThFAST: {rule: thesis}\nmissing: {}\n"),
                           "study.yaml", &listing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("no parameter"), std::string::npos);
  }
  EXPECT_THROW(search_space_from_yaml(yaml("ORBextractor.nLevels: {type: float}\n"), "s", &listing),
               InputError);
  EXPECT_THROW(
      search_space_from_yaml(yaml("ORBextractor.nLevels: {min: 0, max: 5}\n"), "s", &listing),
      InputError);
}

TEST(ParameterListing, BadListingsAreInputErrors) {
  const auto bad = [](const char* text) {
    EXPECT_THROW(parse_parameter_listing(nlohmann::json::parse(text), "stvo"), InputError) << text;
  };
  bad(R"({"params": []})");
  bad(R"({"parameters": [{"name": "a", "type": "int", "default": 1.5}]})");
  bad(R"({"parameters": [{"name": "a", "type": "weird", "default": 1}]})");
  bad(R"({"parameters": [{"name": "a", "type": "categorical", "default": "x"}]})");
  bad(R"({"parameters": [{"name": "a", "type": "int"}]})");
}

// A grid of a million values (the most `points:` allows) is checked for values listed twice in
// n log n: comparing every pair took hours (a 100,002-point range timed out the search-space
// fuzz harness). A value listed twice is still refused, categorical ones too.
TEST(Parameter, AMillionValuesAreCheckedForDuplicatesQuickly) {
  const auto grid = evenly_spaced_values(ParamType::kFloat, 0.0, 1.0, 1000000);
  EXPECT_EQ(Parameter::values("x", ParamType::kFloat, grid).values().size(), 1000000u);
  EXPECT_THROW(Parameter::values("x", ParamType::kInt,
                                 {ParamValue{std::int64_t{3}}, ParamValue{std::int64_t{1}},
                                  ParamValue{std::int64_t{3}}}),
               std::invalid_argument);
  EXPECT_THROW(Parameter::values("c", ParamType::kCategorical,
                                 {ParamValue{std::string("a")}, ParamValue{std::string("b")},
                                  ParamValue{std::string("a")}}),
               std::invalid_argument);
}

// A listing entry without a name whose text is not UTF-8 is an InputError; the message's own
// JSON dump threw nlohmann's type_error before (found by the target-file fuzz harness).
TEST(ParameterListing, AnEntryThatIsNotUtf8IsAnInputError) {
  nlohmann::json listing = {{"parameters", nlohmann::json::array({{{"nam", "\xff\xfe"}}})}};
  EXPECT_THROW(parse_parameter_listing(listing, "t.yaml"), InputError);
}

}  // namespace
}  // namespace slamtune
