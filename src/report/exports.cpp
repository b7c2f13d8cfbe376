#include "report/exports.hpp"

#include <fmt/format.h>
#include <xlsxwriter.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "core/input_error.hpp"

namespace slamtune::report {

namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw InputError(path, 0, "cannot write file (check the folder exists and is writable)");
  out << text;
  if (!out) throw InputError(path, 0, "write failed (disk full?)");
}

}  // namespace

std::string csv_text(const Table& table) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c > 0) out += ',';
    out += csv_field(table.columns[c]);
  }
  out += "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      // Shortest round-trip text: a CSV read back gives the same doubles.
      if (c > 0) out += ',';
      out += csv_field(cell_text(row[c], 0));
    }
    out += "\n";
  }
  return out;
}

std::vector<std::string> write_csv_tables(const std::vector<Table>& tables,
                                          const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "cannot create folder: " + ec.message());
  std::vector<std::string> paths;
  for (const auto& table : tables) {
    const std::string path = (std::filesystem::path(dir) / (table.name + ".csv")).string();
    write_file(path, csv_text(table));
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
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const auto row = static_cast<lxw_row_t>(r + 1);
      for (std::size_t c = 0; c < table.rows[r].size(); ++c) {
        const auto col = static_cast<lxw_col_t>(c);
        const Cell& cell = table.rows[r][c];
        if (const auto* d = std::get_if<double>(&cell)) {
          worksheet_write_number(ws, row, col, *d, nullptr);
        } else if (const auto* i = std::get_if<std::int64_t>(&cell)) {
          worksheet_write_number(ws, row, col, static_cast<double>(*i), nullptr);
        } else if (const auto* s = std::get_if<std::string>(&cell)) {
          worksheet_write_string(ws, row, col, s->c_str(), nullptr);
        }
      }
    }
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
    for (const auto& row : table.rows) {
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
    }
    out.push_back(
        {{"name", table.name}, {"title", table.title}, {"columns", table.columns}, {"rows", rows}});
  }
  return {{"tables", out}};
}

void write_json(const nlohmann::json& document, const std::string& path) {
  write_file(path, document.dump(2) + "\n");
}

}  // namespace slamtune::report
