#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "core/input_error.hpp"
#include "vo/parameters.hpp"

using namespace slamtune;
using namespace slamtune::vo;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Parameters, AtLeastFortyWithUniqueNamesAndOrbSlamNames) {
  const auto& specs = parameter_specs();
  EXPECT_GE(specs.size(), 40u);
  std::set<std::string> names;
  for (const auto& s : specs) {
    EXPECT_TRUE(names.insert(s.name).second) << "duplicate " << s.name;
    EXPECT_FALSE(s.description.empty()) << s.name;
    EXPECT_TRUE(s.name.find('.') != std::string::npos || s.name == "ThDepth") << s.name;
  }
  for (const char* required :
       {"ORBextractor.nFeatures", "ORBextractor.scaleFactor", "ORBextractor.nLevels",
        "ORBextractor.iniThFAST", "ORBextractor.minThFAST", "ThDepth", "MapPoint.minObservations",
        "Matcher.TH_HIGH", "Matcher.TH_LOW", "LocalBA.iterations", "Debug.placebo"})
    EXPECT_TRUE(names.contains(required)) << required;
}

TEST(Parameters, JsonListingHasTheAgreedShape) {
  const auto j = parameters_json();
  ASSERT_TRUE(j.contains("parameters"));
  const auto& list = j["parameters"];
  EXPECT_EQ(list.size(), parameter_specs().size());
  bool saw_categorical = false;
  for (const auto& p : list) {
    for (const char* key : {"name", "type", "default", "description"})
      EXPECT_TRUE(p.contains(key)) << p.dump();
    const auto type = p["type"].get<std::string>();
    // Numeric bounds exist exactly for numeric types; a bool or categorical has none to list.
    const bool numeric = type == "int" || type == "float";
    EXPECT_EQ(p.contains("min"), numeric) << p.dump();
    EXPECT_EQ(p.contains("max"), numeric) << p.dump();
    EXPECT_TRUE(type == "int" || type == "float" || type == "bool" || type == "categorical");
    if (type == "categorical") {
      saw_categorical = true;
      ASSERT_TRUE(p.contains("choices"));
      const auto choices = p["choices"].get<std::vector<std::string>>();
      EXPECT_NE(std::find(choices.begin(), choices.end(), p["default"].get<std::string>()),
                choices.end());
    } else {
      EXPECT_FALSE(p.contains("choices"));
    }
    if (type == "int") {
      EXPECT_TRUE(p["default"].is_number_integer());
      EXPECT_LE(p["min"].get<long long>(), p["default"].get<long long>()) << p["name"];
      EXPECT_GE(p["max"].get<long long>(), p["default"].get<long long>()) << p["name"];
    }
    if (type == "float") {
      EXPECT_LE(p["min"].get<double>(), p["default"].get<double>()) << p["name"];
      EXPECT_GE(p["max"].get<double>(), p["default"].get<double>()) << p["name"];
    }
  }
  EXPECT_TRUE(saw_categorical);
  const auto nfeatures = std::find_if(list.begin(), list.end(), [](const auto& p) {
    return p["name"] == "ORBextractor.nFeatures";
  });
  EXPECT_EQ((*nfeatures)["default"], 2000);
}

// Every parameter: its default and both range ends are accepted; values just outside, text of the
// wrong kind and a fractional integer are rejected with the key and its valid range named.
TEST(Parameters, EveryParameterValidatesItsRange) {
  for (const auto& spec : parameter_specs()) {
    Settings s;
    const std::string name = spec.name;
    EXPECT_NO_THROW(set_parameter(s, name, value_text(Settings{}, spec))) << name;
    switch (spec.type) {
      case ParamType::integer:
      case ParamType::real: {
        const auto fmt_value = [&](double v) {
          return spec.type == ParamType::integer ? std::to_string(static_cast<long long>(v))
                                                 : std::to_string(v);
        };
        EXPECT_NO_THROW(set_parameter(s, name, fmt_value(spec.min))) << name;
        EXPECT_NO_THROW(set_parameter(s, name, fmt_value(spec.max))) << name;
        const double step = spec.type == ParamType::integer ? 1.0 : 1e-3 * (spec.max - spec.min);
        for (const double bad : {spec.min - step, spec.max + step}) {
          const auto message = error_of([&] { set_parameter(s, name, fmt_value(bad)); });
          EXPECT_NE(message.find(name), std::string::npos) << message;
          EXPECT_NE(message.find("in ["), std::string::npos) << message;
        }
        EXPECT_FALSE(error_of([&] { set_parameter(s, name, "abc"); }).empty()) << name;
        if (spec.type == ParamType::integer) {
          EXPECT_FALSE(
              error_of([&] { set_parameter(s, name, fmt_value(spec.min) + ".5"); }).empty())
              << name;
        }
        break;
      }
      case ParamType::boolean:
        EXPECT_NO_THROW(set_parameter(s, name, "false"));
        EXPECT_NO_THROW(set_parameter(s, name, "true"));
        EXPECT_NE(error_of([&] { set_parameter(s, name, "maybe"); }).find("true or false"),
                  std::string::npos);
        break;
      case ParamType::categorical:
        for (const auto& c : spec.choices) EXPECT_NO_THROW(set_parameter(s, name, c));
        EXPECT_NE(error_of([&] { set_parameter(s, name, "nonsense"); }).find("one of"),
                  std::string::npos);
        break;
    }
  }
}

TEST(Parameters, SetChangesTheField) {
  Settings s;
  apply_assignment(s, "ORBextractor.nFeatures=1500");
  apply_assignment(s, "ORBextractor.scaleFactor=1.3");
  apply_assignment(s, "LocalBA.enabled=false");
  apply_assignment(s, "PoseOptimization.robustKernel=cauchy");
  EXPECT_EQ(s.n_features, 1500);
  EXPECT_DOUBLE_EQ(s.scale_factor, 1.3);
  EXPECT_FALSE(s.local_ba);
  EXPECT_EQ(s.robust_kernel, "cauchy");
}

TEST(Parameters, UnknownKeyAndMalformedAssignment) {
  Settings s;
  EXPECT_NE(error_of([&] {
              apply_assignment(s, "ORBextractor.nFeature=10");
            }).find("unknown parameter 'ORBextractor.nFeature'"),
            std::string::npos);
  EXPECT_FALSE(error_of([&] { apply_assignment(s, "nFeatures"); }).empty());
}

TEST(Parameters, CrossChecks) {
  Settings s;
  s.min_th_fast = 30;
  s.ini_th_fast = 20;
  EXPECT_THROW(validate_settings(s), InputError);
  s = Settings{};
  s.th_low = 120;
  EXPECT_THROW(validate_settings(s), InputError);
  EXPECT_NO_THROW(validate_settings(Settings{}));
}

TEST(Parameters, YamlFileErrorsNameFileAndLine) {
  const auto file = std::filesystem::temp_directory_path() / "stvo_params_test.yaml";
  std::ofstream(file) << "ORBextractor.nFeatures: 1200\nThDepth: 40.5\n";
  Settings s;
  apply_yaml_file(s, file);
  EXPECT_EQ(s.n_features, 1200);
  EXPECT_DOUBLE_EQ(s.th_depth, 40.5);
  std::ofstream(file) << "ORBextractor.nFeatures: 1200\nORBextractor.nLevels: 40\n";
  auto message = error_of([&] { apply_yaml_file(s, file); });
  EXPECT_NE(message.find("stvo_params_test.yaml:2"), std::string::npos) << message;
  EXPECT_NE(message.find("[1, 12]"), std::string::npos) << message;
  std::ofstream(file) << "Foo.bar: 1\n";
  message = error_of([&] { apply_yaml_file(s, file); });
  EXPECT_NE(message.find("stvo_params_test.yaml:1"), std::string::npos) << message;
  std::ofstream(file) << "ORBextractor.nFeatures: [1, 2]\n";
  EXPECT_THROW(apply_yaml_file(s, file), InputError);
  std::filesystem::remove(file);
  EXPECT_THROW(apply_yaml_file(s, file), InputError);
}
