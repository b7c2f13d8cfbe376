#include "target/settings_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "core/input_error.hpp"

namespace slamtune::target {
namespace {

const std::filesystem::path kOrbDir =
    std::filesystem::path(SLAMTUNE_SHARED_DIR) / "testdata/orbslam2";

// Lines of `a` and `b` that differ (same line count required).
std::vector<std::pair<std::string, std::string>> changed_lines(const std::string& a,
                                                               const std::string& b) {
  std::vector<std::pair<std::string, std::string>> diff;
  std::istringstream in_a(a), in_b(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(in_a, la));
    const bool gb = static_cast<bool>(std::getline(in_b, lb));
    if (!ga && !gb) break;
    if (ga != gb) {
      diff.emplace_back(ga ? la : "<none>", gb ? lb : "<none>");
      continue;
    }
    if (la != lb) diff.emplace_back(la, lb);
  }
  return diff;
}

TEST(SettingsWriter, OrbSlam2FilesRoundTripByteForByte) {
  if (!std::filesystem::exists(kOrbDir)) GTEST_SKIP() << "no ORB-SLAM2 settings in ../shared";
  for (const char* name : {"KITTI00-02.yaml", "KITTI03.yaml", "KITTI04-12.yaml", "EuRoC.yaml"}) {
    const std::string text = read_text_file(kOrbDir / name);
    EXPECT_EQ(guess_settings_format(kOrbDir / name, text), SettingsFormat::opencv_yaml);
    EXPECT_EQ(patch_settings(text, SettingsFormat::opencv_yaml, {}, name), text) << name;
  }
}

TEST(SettingsWriter, OrbSlam2TunedKeysChangeAndNothingElse) {
  if (!std::filesystem::exists(kOrbDir)) GTEST_SKIP() << "no ORB-SLAM2 settings in ../shared";
  const std::string text = read_text_file(kOrbDir / "EuRoC.yaml");
  const Config config{{"ORBextractor.iniThFAST", std::int64_t{24}},
                      {"ORBextractor.scaleFactor", 1.35},
                      {"Viewer.PointSize", std::int64_t{3}},
                      {"ThDepth", 42.5}};
  const std::string patched = patch_settings(text, SettingsFormat::opencv_yaml, config, "EuRoC");
  const auto diff = changed_lines(text, patched);
  ASSERT_EQ(diff.size(), 4u);
  EXPECT_EQ(diff[0].second, "ThDepth: 42.5");
  EXPECT_EQ(diff[1].second, "ORBextractor.scaleFactor: 1.35");
  EXPECT_EQ(diff[2].second, "ORBextractor.iniThFAST: 24");
  EXPECT_EQ(diff[3].second, "Viewer.PointSize:3");  // the missing space stays missing
  // OpenCV itself reads the result, matrices included.
  cv::FileStorage fs(patched, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(static_cast<int>(fs["ORBextractor.iniThFAST"]), 24);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["ORBextractor.scaleFactor"]), 1.35);
  EXPECT_EQ(static_cast<int>(fs["Viewer.PointSize"]), 3);
  cv::Mat k;
  fs["LEFT.K"] >> k;
  EXPECT_EQ(k.rows, 3);
  EXPECT_DOUBLE_EQ(k.at<double>(0, 0), 458.654);
  // A matrix child is addressed under its parent, not confused with a top-level key.
  EXPECT_THROW(patch_settings(text, SettingsFormat::opencv_yaml, {{"rows", std::int64_t{2}}}, "E"),
               InputError);
}

TEST(SettingsWriter, UnknownKeyFailsUnlessAdding) {
  const std::string text = "%YAML:1.0\n# c\nA.b: 1\n";
  try {
    patch_settings(text, SettingsFormat::opencv_yaml, {{"A.c", std::int64_t{2}}}, "t.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("A.c"), std::string::npos);
  }
  EXPECT_EQ(patch_settings(text, SettingsFormat::opencv_yaml, {{"A.c", true}}, "t.yaml",
                           {.add_missing_keys = true}),
            "%YAML:1.0\n# c\nA.b: 1\nA.c: 1\n");
}

TEST(SettingsWriter, PlainYamlNestedKeysAndComments) {
  const std::string text =
      "# top comment\n"
      "tracker:\n"
      "  features: 1000   # how many\n"
      "  ratio: 0.8\n"
      "  mode: \"fast\"\n"
      "mapper:\n"
      "  features: 50\n"
      "list:\n"
      "  - 1\n"
      "  - 2\n";
  const std::string patched = patch_settings(text, SettingsFormat::yaml,
                                             {{"tracker.features", std::int64_t{1500}},
                                              {"tracker.mode", std::string("slow \"x\"")},
                                              {"mapper.features", std::int64_t{60}}},
                                             "t.yaml");
  EXPECT_EQ(patched,
            "# top comment\n"
            "tracker:\n"
            "  features: 1500   # how many\n"
            "  ratio: 0.8\n"
            "  mode: \"slow \\\"x\\\"\"\n"
            "mapper:\n"
            "  features: 60\n"
            "list:\n"
            "  - 1\n"
            "  - 2\n");
}

TEST(SettingsWriter, JsonKeepsFormatting) {
  const std::string text =
      "{\n  \"a\": {\"b\": 1,  \"c\": [1, 2]},\n  \"flat.key\": \"s\",\n  \"d\": true\n}\n";
  const std::string patched =
      patch_settings(text, SettingsFormat::json,
                     {{"a.b", 2.5}, {"flat.key", std::string("t")}, {"d", false}}, "t.json");
  EXPECT_EQ(
      patched,
      "{\n  \"a\": {\"b\": 2.5,  \"c\": [1, 2]},\n  \"flat.key\": \"t\",\n  \"d\": false\n}\n");
  const std::string added = patch_settings(text, SettingsFormat::json, {{"e", std::int64_t{3}}},
                                           "t.json", {.add_missing_keys = true});
  EXPECT_EQ(nlohmann::json::parse(added)["e"], 3);
  EXPECT_THROW(patch_settings("{\"a\": 1,,}", SettingsFormat::json, {}, "bad.json"), InputError);
}

TEST(SettingsWriter, IniAndKeyValue) {
  const std::string ini = "; comment\n[tracker]\nfeatures = 1000 ; inline\n[mapper]\nfeatures=5\n";
  EXPECT_EQ(
      patch_settings(ini, SettingsFormat::ini,
                     {{"tracker.features", std::int64_t{7}}, {"mapper.features", std::int64_t{8}}},
                     "t.ini"),
      "; comment\n[tracker]\nfeatures = 7 ; inline\n[mapper]\nfeatures=8\n");
  const std::string kv = "# settings\nthreshold=20\nname = abc # trailing\n\n";
  EXPECT_EQ(
      patch_settings(kv, SettingsFormat::key_value,
                     {{"threshold", std::int64_t{25}}, {"name", std::string("x y")}}, "t.cfg"),
      "# settings\nthreshold=25\nname = x y # trailing\n\n");
  EXPECT_THROW(patch_settings("no separator here\n", SettingsFormat::key_value, {}, "t.cfg"),
               InputError);
}

TEST(SettingsWriter, FreshFilesAndValueSpelling) {
  EXPECT_EQ(write_settings(SettingsFormat::yaml, {{"a", 1.0}, {"b", true}}), "a: 1.0\nb: true\n");
  EXPECT_EQ(write_settings(SettingsFormat::opencv_yaml, {{"b", true}}), "%YAML:1.0\nb: 1\n");
  EXPECT_EQ(
      nlohmann::json::parse(write_settings(SettingsFormat::json, {{"a", std::int64_t{2}}}))["a"],
      2);
  EXPECT_EQ(parse_settings_format("opencv_yaml", "x"), SettingsFormat::opencv_yaml);
  EXPECT_THROW(parse_settings_format("toml", "x"), InputError);
}

// An INI key the template lacks goes where reading the file back finds it: "section.key" into
// that [section], any other key before the first header. Appended at the end it landed in the
// last section, as another key, and every later patch appended it again (found by the settings
// fuzz harness: patching was not idempotent).
TEST(SettingsWriter, MissingIniKeysGoWhereTheyAreReadBack) {
  const std::string text = "top = 1\n[section]\nkey = 1\n; comment\n[other]\na = 2\n";
  const Config values = {{"section.new", std::int64_t{3}},
                         {"global", std::int64_t{4}},
                         {"other.a", std::int64_t{5}},
                         {"fresh.key", std::int64_t{6}}};
  const auto once = patch_settings(text, SettingsFormat::ini, values, "t.ini", {true});
  EXPECT_EQ(once,
            "top = 1\nfresh.key=6\nglobal=4\n[section]\nkey = 1\n; comment\nnew=3\n[other]\n"
            "a = 5\n");
  EXPECT_EQ(patch_settings(once, SettingsFormat::ini, values, "t.ini", {true}), once);
  // Without a section header, and without a last newline, keys follow the last line.
  EXPECT_EQ(patch_settings("a = 1", SettingsFormat::ini, {{"b", std::int64_t{2}}}, "t.ini", {true}),
            "a = 1\nb=2\n");
}

// A JSON template with a string that is not valid JSON (here bytes that are not UTF-8) is
// rejected naming its line; it crashed slamtune with nlohmann's uncaught parse_error before (found
// by the settings fuzz harness).
TEST(SettingsWriter, AJsonStringThatIsNotValidJsonIsAnErrorNamingItsLine) {
  const std::string text = "{\"a\": 1,\n \"b\\xff\xfe\": 2}\n";
  try {
    patch_settings(text, SettingsFormat::json, {{"a", std::int64_t{2}}}, "t.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("is not valid JSON"), std::string::npos) << e.what();
  }
}

// An empty value right before a comment: the new value is kept apart from the comment, so that
// patching again finds the same value (before, `Camera.fx: ;note` became `718.856;note`, which
// the next patch read as one value and cut; found by the settings fuzz harness).
TEST(SettingsWriter, AnEmptyValueBeforeACommentStaysApartFromIt) {
  const Config values = {{"Camera.fx", 718.856}};
  const auto ini = patch_settings("Camera.fx: ;note\n", SettingsFormat::ini, values, "t.ini");
  EXPECT_EQ(ini, "Camera.fx: 718.856 ;note\n");
  EXPECT_EQ(patch_settings(ini, SettingsFormat::ini, values, "t.ini"), ini);
  const auto kv = patch_settings("Camera.fx=#note\n", SettingsFormat::key_value, values, "t.txt");
  EXPECT_EQ(patch_settings(kv, SettingsFormat::key_value, values, "t.txt"), kv);
}

// Text after a quoted value (`a = "x" y`) is no value readers agree on: rejected naming the line,
// in INI and YAML alike. Patched, it lost its quotes and kept the text, and the next patch
// replaced a different value (found by the settings fuzz harness).
TEST(SettingsWriter, TextAfterAQuotedValueIsAnErrorNamingItsLine) {
  for (const auto& [text, format] :
       {std::pair{std::string("b = 1\na=\"x\": {y}\n"), SettingsFormat::ini},
        std::pair{std::string("b: 1\na: \"x\" y\n"), SettingsFormat::yaml}}) {
    try {
      patch_settings(text, format, {{"b", std::int64_t{2}}}, "t");
      FAIL() << "expected InputError for " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2u);
      EXPECT_NE(std::string(e.what()).find("text follows the closing quote"), std::string::npos);
    }
  }
  // A comment after the quote is fine.
  EXPECT_EQ(
      patch_settings("a = \"x\" ; note\n", SettingsFormat::ini, {{"a", std::string("y")}}, "t"),
      "a = y ; note\n");
}

}  // namespace
}  // namespace slamtune::target
