#include "core/config.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace slamtune {
namespace {

TEST(Config, ValuesPrintSoTheyReadBack) {
  EXPECT_EQ(to_string(ParamValue{true}), "true");
  EXPECT_EQ(to_string(ParamValue{std::int64_t{12}}), "12");
  EXPECT_EQ(to_string(ParamValue{2.0}), "2.0");
  EXPECT_EQ(to_string(ParamValue{0.1}), "0.1");
  EXPECT_EQ(to_string(ParamValue{std::string("fast")}), "fast");
  EXPECT_DOUBLE_EQ(to_double(ParamValue{std::int64_t{3}}), 3.0);
  EXPECT_THROW(to_double(ParamValue{std::string("x")}), std::invalid_argument);
}

TEST(Config, JsonRoundTripKeepsTypes) {
  const Config c = {{"ORBextractor.nFeatures", std::int64_t{2000}},
                    {"ORBextractor.scaleFactor", 1.2},
                    {"Viewer.enabled", false},
                    {"mode", std::string("stereo")}};
  const Config back = config_from_json(to_json(c));
  EXPECT_EQ(back, c);
  EXPECT_EQ(config_key(c),
            "ORBextractor.nFeatures=2000,ORBextractor.scaleFactor=1.2,Viewer.enabled=false,"
            "mode=stereo");
}

}  // namespace
}  // namespace slamtune
