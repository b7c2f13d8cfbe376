#pragma once
// One self-contained HTML page: styles inline, SVG figures inline, PNG figures as base64 data
// URIs, no scripts and no external files, so the page can be mailed or archived as it is.

#include <cstdint>
#include <string>
#include <vector>

#include "report/table.hpp"

namespace slamtune::report {

struct Figure {
  std::string caption;
  std::string svg;                // inline SVG document (an XML declaration is dropped), or
  std::vector<std::uint8_t> png;  // PNG bytes, embedded as a data URI
};

struct Section {
  std::string heading;
  std::vector<std::string> paragraphs;  // plain text, escaped
  std::vector<Table> tables;
  std::vector<Figure> figures;
  bool figures_in_a_row = false;  // side by side (wrapping on a narrow screen), not stacked
};

struct HtmlPage {
  std::string title;
  std::string subtitle;
  std::vector<Section> sections;
};

std::string render_html(const HtmlPage& page);
// Pieces of render_html, for other pages built of the same parts (the live dashboard):
// a section's paragraphs, figures and tables (not its heading); `figure_count` numbers the
// inline SVGs of one page so their ids stay apart.
std::string render_section_body(const Section& section, std::size_t& figure_count);
std::string render_table(const Table& table);
// An SVG document as an inline element: the XML declaration dropped, its ids prefixed.
std::string inline_svg(const std::string& svg, const std::string& id_prefix);
// The page's style sheet (no <style> tags).
std::string page_style();
std::string html_escape(const std::string& text);
std::string base64_encode(const std::vector<std::uint8_t>& bytes);

}  // namespace slamtune::report
