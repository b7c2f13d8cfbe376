#include "report/html_page.hpp"

#include <fmt/format.h>

namespace slamtune::report {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64_encode(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) |
                            std::uint32_t{bytes[i + 2]};
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

constexpr const char* kStyle = R"(
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em;overflow-wrap:break-word}
h1{border-bottom:3px solid #2b6cb0;padding-bottom:.3em}
h2{margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:13px}
.table-scroll{overflow-x:auto;margin:1em 0}
th,td{border:1px solid #bbb;padding:3px 8px;text-align:right;vertical-align:top}
td.long{text-align:left;overflow-wrap:anywhere}
th{background:#e8eef6}
td:first-child,th:first-child{text-align:left}
caption{caption-side:top;text-align:left;font-weight:bold;padding:4px 0}
figure{margin:1em 0}
figure svg,figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:13px;color:#555}
.figure-row{display:flex;flex-wrap:wrap;gap:1em}
.figure-row figure{flex:1 1 320px;min-width:0}
.subtitle{color:#555}
)";

// Text cells longer than this are left-aligned and may wrap.
constexpr std::size_t kLongCell = 40;

std::string strip_xml_declaration(const std::string& svg) {
  if (svg.rfind("<?xml", 0) == 0) {
    const auto end = svg.find("?>");
    if (end != std::string::npos) return svg.substr(end + 2);
  }
  return svg;
}

// Several SVG documents inlined in one page share one id space: cairo names its glyphs and
// clips "glyph0-1", "clip1" in every file, so a later figure would draw with an earlier one's
// glyphs. Each figure's ids (and the references to them) get a prefix of their own.
std::string prefix_svg_ids(const std::string& svg, const std::string& prefix) {
  std::string out;
  out.reserve(svg.size() + svg.size() / 20);
  const std::string patterns[] = {"id=\"", "href=\"#", "url(#"};
  std::size_t i = 0;
  while (i < svg.size()) {
    bool matched = false;
    for (const auto& pattern : patterns) {
      if (svg.compare(i, pattern.size(), pattern) == 0) {
        out += pattern;
        out += prefix;
        i += pattern.size();
        matched = true;
        break;
      }
    }
    if (!matched) out += svg[i++];
  }
  return out;
}

// A config ("name=value,name=value,...") has no space to wrap at: a break opportunity after
// each comma makes it wrap between parameters, and (td.long in kStyle) a "name=value" longer
// than its column may still break anywhere, so the column narrows until the table fits.
std::string render_cell(const Cell& cell) {
  const std::string text = html_escape(cell_text(cell, 6));
  if (!std::holds_alternative<std::string>(cell) || text.size() <= kLongCell) {
    return "<td>" + text + "</td>";
  }
  std::string out = "<td class=\"long\">";
  for (const char c : text) {
    out += c;
    if (c == ',') out += "<wbr>";
  }
  return out + "</td>";
}

}  // namespace

// Each table in a box that scrolls sideways: a table that still does not fit (many columns of
// numbers, which never wrap) scrolls on its own instead of widening the page.
std::string render_table(const Table& table) {
  std::string out = "<div class=\"table-scroll\"><table>";
  if (!table.title.empty()) out += "<caption>" + html_escape(table.title) + "</caption>";
  out += "<thead><tr>";
  for (const auto& c : table.columns) out += "<th>" + html_escape(c) + "</th>";
  out += "</tr></thead><tbody>\n";
  table.for_each_row([&](const std::vector<Cell>& row) {
    out += "<tr>";
    for (const auto& cell : row) out += render_cell(cell);
    out += "</tr>\n";
  });
  return out + "</tbody></table></div>\n";
}

std::string inline_svg(const std::string& svg, const std::string& id_prefix) {
  return prefix_svg_ids(strip_xml_declaration(svg), id_prefix);
}

std::string render_section_body(const Section& section, std::size_t& figure_count) {
  std::string out;
  for (const auto& p : section.paragraphs) out += "<p>" + html_escape(p) + "</p>\n";
  if (section.figures_in_a_row && !section.figures.empty()) out += "<div class=\"figure-row\">";
  for (const auto& figure : section.figures) {
    out += "<figure>";
    if (!figure.svg.empty()) {
      out += inline_svg(figure.svg, fmt::format("f{}-", figure_count));
      ++figure_count;
    } else if (!figure.png.empty()) {
      out += "<img alt=\"" + html_escape(figure.caption) + "\" src=\"data:image/png;base64," +
             base64_encode(figure.png) + "\">";
    }
    if (!figure.caption.empty()) {
      out += "<figcaption>" + html_escape(figure.caption) + "</figcaption>";
    }
    out += "</figure>\n";
  }
  if (section.figures_in_a_row && !section.figures.empty()) out += "</div>\n";
  for (const auto& table : section.tables) out += render_table(table);
  return out;
}

std::string page_style() {
  return kStyle;
}

std::string render_html(const HtmlPage& page) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
  out += "<title>" + html_escape(page.title) + "</title><style>" + kStyle + "</style></head>\n";
  out += "<body>\n<h1>" + html_escape(page.title) + "</h1>\n";
  if (!page.subtitle.empty())
    out += "<p class=\"subtitle\">" + html_escape(page.subtitle) + "</p>\n";
  if (page.sections.size() > 1) {
    out += "<nav><ul>";
    for (std::size_t i = 0; i < page.sections.size(); ++i) {
      out +=
          fmt::format("<li><a href=\"#s{}\">{}</a></li>", i, html_escape(page.sections[i].heading));
    }
    out += "</ul></nav>\n";
  }
  std::size_t figure_count = 0;
  for (std::size_t i = 0; i < page.sections.size(); ++i) {
    const auto& section = page.sections[i];
    out += fmt::format("<section id=\"s{}\"><h2>{}</h2>\n", i, html_escape(section.heading));
    out += render_section_body(section, figure_count);
    out += "</section>\n";
  }
  return out + "</body></html>\n";
}

}  // namespace slamtune::report
