#include "report/exports.hpp"
#include "report_test_files.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/html_page.hpp"

namespace slamtune::report {
namespace {

Table sample_table() {
  Table t;
  t.name = "baseline";
  t.title = "Default config, 100 runs";
  t.columns = {"sequence", "mean", "runs", "note"};
  t.add_row({std::string("00m"), 0.96651234567891234, std::int64_t{100}, std::string("a,\"b\"")});
  t.add_row({std::string("01m"), std::monostate{}, std::int64_t{0}, std::monostate{}});
  return t;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("slamtune_report_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

using testing::read_all;

TEST(Table, RejectsRowsOfTheWrongLength) {
  Table t = sample_table();
  EXPECT_THROW(t.add_row({std::string("x")}), std::invalid_argument);
}

TEST(Csv, QuotesAndRoundTripsDoubles) {
  const std::string text = csv_text(sample_table());
  EXPECT_EQ(text,
            "sequence,mean,runs,note\n"
            "00m,0.9665123456789123,100,\"a,\"\"b\"\"\"\n"
            "01m,,0,\n");
  const auto dir = temp_dir("csv");
  const auto paths = write_csv_tables({sample_table()}, (dir / "out").string());
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(read_all(paths[0]), text);
}

// A long generated table is formatted in chunks on every core: its text is still every row
// once, in order, after the stored rows, and a bad row still stops it with its number.
TEST(Csv, ALongGeneratedTableIsWrittenInOrderWhateverTheChunks) {
  Table t{"long", "", {"i", "x", "name"}, {}};
  t.add_row({std::int64_t{-1}, 0.5, std::string("stored, quoted")});
  t.generated = 70'001;  // more than four chunks, and not a whole number of them
  t.generate = [](std::size_t i, std::vector<Cell>& row) {
    row.emplace_back(static_cast<std::int64_t>(i));
    row.emplace_back(static_cast<double>(i) / 10.0);
    row.emplace_back(std::string("r") + std::to_string(i));
  };
  std::string expected = "i,x,name\n-1,0.5,\"stored, quoted\"\n";
  for (std::size_t i = 0; i < t.generated; ++i) {
    expected += std::to_string(i) + "," + cell_text(Cell{static_cast<double>(i) / 10.0}, 0) + ",r" +
                std::to_string(i) + "\n";
  }
  // (Compared by size, then by the first difference: gtest's diff of two 1.5 MB texts of
  // lines would take minutes.)
  const std::string text = csv_text(t);
  ASSERT_EQ(text.size(), expected.size());
  const auto differs = std::mismatch(text.begin(), text.end(), expected.begin()).first;
  EXPECT_TRUE(differs == text.end())
      << "first difference at byte " << (differs - text.begin()) << ": "
      << std::string(differs, text.begin() + std::min<std::ptrdiff_t>(
                                                 differs - text.begin() + 40,
                                                 static_cast<std::ptrdiff_t>(text.size())));

  t.generate = [](std::size_t i, std::vector<Cell>& row) {
    row.emplace_back(static_cast<std::int64_t>(i));
    row.emplace_back(1.0);
    if (i != 50'000) row.emplace_back(std::string("ok"));  // row 50,000 is one cell short
  };
  try {
    csv_text(t);
    FAIL() << "a short generated row was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generated row 50000"), std::string::npos) << e.what();
  }
}

TEST(Json, EmptyCellsAreNull) {
  const auto j = tables_json({sample_table()});
  ASSERT_EQ(j["tables"].size(), 1u);
  EXPECT_EQ(j["tables"][0]["name"], "baseline");
  EXPECT_TRUE(j["tables"][0]["rows"][1][1].is_null());
  EXPECT_EQ(j["tables"][0]["rows"][0][2].get<std::int64_t>(), 100);
}

TEST(Xlsx, WritesAZipWorkbookWithOneSheetPerTable) {
  const auto dir = temp_dir("xlsx");
  Table second = sample_table();
  second.name = "a-very-long-table-name-that-excel-would-refuse-as-is";
  Table third = second;  // same name after cutting: must be made unique
  const auto path = (dir / "study.xlsx").string();
  write_xlsx({sample_table(), second, third}, path);
  const std::string bytes = read_all(path);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 2), "PK");  // an OOXML workbook is a zip archive
  // Sheet names are stored uncompressed in the zip's central directory as file names.
  EXPECT_NE(bytes.find("xl/worksheets/sheet3.xml"), std::string::npos);
  EXPECT_EQ(bytes.find("xl/worksheets/sheet4.xml"), std::string::npos);
}

TEST(Html, IsSelfContainedWithInlineSvgAndBase64Png) {
  HtmlPage page;
  page.title = "Study <demo>";
  Section s;
  s.heading = "Baseline";
  s.paragraphs = {"Runs & CIs"};
  s.tables = {sample_table()};
  s.figures.push_back(
      {"an svg",
       "<?xml version=\"1.0\"?><svg xmlns=\"http://www.w3.org/2000/svg\"><g id=\"glyph0-1\"/>"
       "<use xlink:href=\"#glyph0-1\"/><path clip-path=\"url(#clip1)\"/></svg>",
       {}});
  s.figures.push_back({"a png", "", {0x89, 'P', 'N', 'G'}});
  page.sections = {s, s};
  const std::string html = render_html(page);
  EXPECT_NE(html.find("<title>Study &lt;demo&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("Runs &amp; CIs"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_NE(html.find("<svg xmlns"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,iVBORw=="), std::string::npos);
  // Each inlined SVG gets its own id prefix (sections repeat the same figure here).
  EXPECT_NE(html.find("id=\"f0-glyph0-1\""), std::string::npos);
  EXPECT_NE(html.find("href=\"#f1-glyph0-1\""), std::string::npos);
  EXPECT_NE(html.find("url(#f1-clip1)"), std::string::npos);
  EXPECT_NE(html.find("<td>0.966512</td>"), std::string::npos);
  // Nothing is fetched: no external references.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(Base64, MatchesRfc4648Vectors) {
  const auto enc = [](const std::string& s) {
    return base64_encode(std::vector<std::uint8_t>(s.begin(), s.end()));
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace slamtune::report
