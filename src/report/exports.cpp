#include "report/exports.hpp"

#include <fmt/format.h>
#include <xlsxwriter.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/input_error.hpp"

namespace slamtune::report {

namespace {

void append_csv_field(std::string& out, std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void append_csv_cell(std::string& out, const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) {
    append_csv_field(out, *s);
  } else {
    // Shortest round-trip text: a CSV read back gives the same doubles.
    append_cell_text(out, cell, 0);
  }
}

// The CSV text of `table`, handed to `flush` a megabyte or so at a time: a table of a million
// rows is written without holding its text.
void append_csv_row(std::string& out, const std::vector<Cell>& row) {
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (c > 0) out += ',';
    append_csv_cell(out, row[c]);
  }
  out += "\n";
}

void write_csv(const Table& table, const std::function<void(const std::string&)>& flush) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c > 0) out += ',';
    append_csv_field(out, table.columns[c]);
  }
  out += "\n";
  for (const auto& row : table.rows) {
    append_csv_row(out, row);
    if (out.size() >= (1u << 20)) {
      flush(out);
      out.clear();
    }
  }
  flush(out);
  // Generated rows (a train step of a million trials) are made and formatted in chunks, one
  // per core at a time, and written in order: formatting was a single core's work while the
  // other waited. A chunk's text is about a megabyte.
  constexpr std::size_t kChunk = 16'384;
  const std::size_t cores =
      table.generated >= 4 * kChunk ? std::max(1u, std::thread::hardware_concurrency()) : 1;
  std::vector<std::string> texts(cores);
  for (std::size_t first = 0; first < table.generated; first += kChunk * cores) {
    for (auto& text : texts) text.clear();  // a chunk not started this round stays empty
    const auto format = [&](std::size_t k) {
      const std::size_t begin = first + k * kChunk;
      table.for_each_generated_row(begin, begin + kChunk, [&](const std::vector<Cell>& row) {
        append_csv_row(texts[k], row);
      });
    };
    {
      // (A future from std::async waits for its thread when destroyed, also when format(0)
      // throws: no chunk outlives the texts.)
      std::vector<std::future<void>> others;
      for (std::size_t k = 1; k < cores && first + k * kChunk < table.generated; ++k)
        others.push_back(std::async(std::launch::async, format, k));
      format(0);
      for (auto& other : others) other.get();
    }
    for (const auto& text : texts) {
      if (!text.empty()) flush(text);
    }
  }
}

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw InputError(path, 0, "cannot write file (check the folder exists and is writable)");
  return out;
}

void check_written(const std::ofstream& out, const std::string& path) {
  if (!out) throw InputError(path, 0, "write failed (disk full?)");
}

void write_file(const std::string& path, const std::string& text) {
  auto out = open_for_writing(path);
  out << text;
  check_written(out, path);
}

}  // namespace

std::string csv_text(const Table& table) {
  std::string text;
  write_csv(table, [&](const std::string& part) { text += part; });
  return text;
}

std::vector<std::string> write_csv_tables(const std::vector<Table>& tables,
                                          const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "cannot create folder: " + ec.message());
  std::vector<std::string> paths;
  for (const auto& table : tables) {
    const std::string path = (std::filesystem::path(dir) / (table.name + ".csv")).string();
    auto out = open_for_writing(path);
    write_csv(table, [&](const std::string& part) {
      out.write(part.data(), static_cast<std::streamsize>(part.size()));
    });
    check_written(out, path);
    paths.push_back(path);
  }
  return paths;
}

void write_xlsx(const std::vector<Table>& tables, const std::string& path) {
  lxw_workbook* workbook = workbook_new(path.c_str());
  if (!workbook) throw InputError(path, 0, "cannot create workbook");
  lxw_format* bold = workbook_add_format(workbook);
  format_set_bold(bold);
  std::set<std::string> used;
  for (const auto& table : tables) {
    // Excel: at most 31 characters, none of []:*?/\ ; names unique ignoring case.
    std::string sheet = table.name.empty() ? "sheet" : table.name;
    for (char& c : sheet) {
      if (std::string_view("[]:*?/\\").find(c) != std::string_view::npos) c = '_';
    }
    sheet = sheet.substr(0, 31);
    std::string unique = sheet;
    for (int k = 2; used.contains(unique); ++k) {
      const std::string suffix = fmt::format("~{}", k);
      unique = sheet.substr(0, 31 - suffix.size()) + suffix;
    }
    used.insert(unique);
    lxw_worksheet* ws = workbook_add_worksheet(workbook, unique.c_str());
    if (!ws) {
      workbook_close(workbook);
      throw InputError(path, 0, fmt::format("cannot add sheet '{}'", unique));
    }
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      worksheet_write_string(ws, 0, static_cast<lxw_col_t>(c), table.columns[c].c_str(), bold);
      const double width = std::clamp(static_cast<double>(table.columns[c].size()) + 2, 10.0, 40.0);
      worksheet_set_column(ws, static_cast<lxw_col_t>(c), static_cast<lxw_col_t>(c), width,
                           nullptr);
    }
    worksheet_freeze_panes(ws, 1, 0);
    // A sheet holds 1,048,576 rows (the header is one); libxlsxwriter drops cells past that
    // without a word, so a longer table is refused instead of cut.
    constexpr std::size_t kSheetRows = 1'048'576;
    if (table.row_count() + 1 > kSheetRows) {
      workbook_close(workbook);
      throw InputError(path, 0,
                       fmt::format("table '{}' has {} rows, more than a sheet holds ({}): use "
                                   "--format csv",
                                   table.name, table.row_count(), kSheetRows - 1));
    }
    lxw_row_t row = 0;
    table.for_each_row([&](const std::vector<Cell>& cells) {
      ++row;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto col = static_cast<lxw_col_t>(c);
        const Cell& cell = cells[c];
        if (const auto* d = std::get_if<double>(&cell)) {
          worksheet_write_number(ws, row, col, *d, nullptr);
        } else if (const auto* i = std::get_if<std::int64_t>(&cell)) {
          worksheet_write_number(ws, row, col, static_cast<double>(*i), nullptr);
        } else if (const auto* s = std::get_if<std::string>(&cell)) {
          worksheet_write_string(ws, row, col, s->c_str(), nullptr);
        }
      }
    });
  }
  const lxw_error error = workbook_close(workbook);
  if (error != LXW_NO_ERROR) {
    throw InputError(path, 0, fmt::format("cannot write workbook: {}", lxw_strerror(error)));
  }
}

nlohmann::json tables_json(const std::vector<Table>& tables) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& table : tables) {
    nlohmann::json rows = nlohmann::json::array();
    table.for_each_row([&](const std::vector<Cell>& row) {
      nlohmann::json cells = nlohmann::json::array();
      for (const auto& cell : row) {
        std::visit(
            [&](const auto& v) {
              using T = std::decay_t<decltype(v)>;
              if constexpr (std::is_same_v<T, std::monostate>) {
                cells.push_back(nullptr);
              } else {
                cells.push_back(v);
              }
            },
            cell);
      }
      rows.push_back(std::move(cells));
    });
    out.push_back(
        {{"name", table.name}, {"title", table.title}, {"columns", table.columns}, {"rows", rows}});
  }
  return {{"tables", out}};
}

void write_json(const nlohmann::json& document, const std::string& path) {
  write_file(path, document.dump(2) + "\n");
}

}  // namespace slamtune::report
