#include "method/score_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "method/csv_reader.hpp"
#include "method/default_interval.hpp"

namespace slamtune::method {

namespace {

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

double number_at(const CsvFile& file, const CsvRow& row, std::size_t column,
                 const std::string& what) {
  if (column >= row.fields.size()) {
    throw InputError(file.path, row.line, fmt::format("missing column {} ({})", column + 1, what));
  }
  const auto value = parse_finite_double(row.fields[column]);
  if (!value) {
    throw InputError(file.path, row.line,
                     fmt::format("column {} ({}): '{}' is not a finite number", column + 1, what,
                                 row.fields[column]));
  }
  return *value;
}

bool looks_like_header(const CsvRow& row) {
  return row.fields.size() >= 2 && !parse_double(row.fields[1]).has_value();
}

}  // namespace

std::vector<DefaultInterval> read_default_intervals(const std::string& path, IntervalKind kind) {
  const CsvFile file = read_csv(path);
  if (file.rows.empty()) throw InputError(path, 0, "no rows: expected sequence,lower,upper");
  // Column roles, by header names or by count.
  std::map<std::string, std::size_t> column;
  std::size_t first = 0;
  if (looks_like_header(file.rows.front())) {
    const auto& header = file.rows.front();
    for (std::size_t i = 0; i < header.fields.size(); ++i) {
      const std::string name = lower_case(header.fields[i]);
      if (name == "sequence" || name == "lower" || name == "upper" || name == "mean" ||
          name == "std" || name == "n") {
        column[name] = i;
      } else {
        throw InputError(path, header.line,
                         fmt::format("unknown column '{}': use sequence, lower, upper, mean, "
                                     "std, n",
                                     header.fields[i]));
      }
    }
    if (!column.contains("sequence")) column["sequence"] = 0;
    first = 1;
  } else {
    const std::size_t width = file.rows.front().fields.size();
    column["sequence"] = 0;
    if (width == 3) {
      column["lower"] = 1;
      column["upper"] = 2;
    } else if (width == 4) {
      column["mean"] = 1;
      column["std"] = 2;
      column["n"] = 3;
    } else {
      throw InputError(path, file.rows.front().line,
                       fmt::format("{} columns: expected sequence,lower,upper or "
                                   "sequence,mean,std,n",
                                   width));
    }
  }
  const bool by_bounds = column.contains("lower") && column.contains("upper");
  const bool by_summary = column.contains("mean") && column.contains("std") && column.contains("n");
  if (!by_bounds && !by_summary) {
    throw InputError(path, file.rows.front().line,
                     "header needs lower and upper, or mean, std and n");
  }
  std::vector<DefaultInterval> intervals;
  for (std::size_t r = first; r < file.rows.size(); ++r) {
    const auto& row = file.rows[r];
    if (row.fields.size() <= column["sequence"])
      throw InputError(path, row.line, "missing sequence");
    const std::string sequence = row.fields[column["sequence"]];
    if (sequence.empty()) throw InputError(path, row.line, "empty sequence name");
    for (const auto& other : intervals) {
      if (other.sequence == sequence) {
        throw InputError(path, row.line, fmt::format("sequence '{}' appears twice", sequence));
      }
    }
    DefaultInterval interval;
    if (by_bounds) {
      interval.sequence = sequence;
      interval.lower = number_at(file, row, column["lower"], "lower");
      interval.upper = number_at(file, row, column["upper"], "upper");
      interval.mean = column.contains("mean") ? number_at(file, row, column["mean"], "mean")
                                              : 0.5 * (interval.lower + interval.upper);
    } else {
      const double n = number_at(file, row, column["n"], "n");
      // Compared before converting: a double beyond size_t's range has no conversion (undefined;
      // found by the score-tables fuzz harness under UBSan).
      if (!(n >= 1 && n <= 1e15) || n != std::floor(n)) {
        throw InputError(path, row.line, "n must be a positive whole number of runs");
      }
      const double sd = number_at(file, row, column["std"], "std");
      if (sd < 0) throw InputError(path, row.line, "std must not be negative");
      interval = interval_from_summary(sequence, number_at(file, row, column["mean"], "mean"), sd,
                                       static_cast<std::size_t>(n), 0.95, kind);
    }
    if (interval.lower > interval.upper) {
      throw InputError(path, row.line, "lower is above upper");
    }
    intervals.push_back(interval);
  }
  if (intervals.empty()) throw InputError(path, 0, "header only: add one row per sequence");
  return intervals;
}

namespace {

Measurement parse_cell(const CsvFile& file, const CsvRow& row, std::size_t column,
                       const std::string& sequence) {
  const std::string cell = column < row.fields.size() ? row.fields[column] : std::string();
  if (cell.empty() || lower_case(cell) == "failed") return Measurement::failure();
  const auto bad = [&](const std::string& why) {
    return InputError(file.path, row.line,
                      fmt::format("sequence {}: '{}' {} (write an ATE, 0 or empty for a failed "
                                  "run, or mean/lower/upper)",
                                  sequence, cell, why));
  };
  if (cell.find('/') == std::string::npos) {
    const auto ate = parse_finite_double(cell);
    if (!ate) throw bad("is not a number");
    if (*ate < 0) throw bad("is negative");
    // The thesis wrote a failed run as ATE 0; no real trajectory has exactly zero error.
    if (*ate == 0.0) return Measurement::failure();
    return Measurement::single(*ate);
  }
  std::vector<double> parts;
  std::size_t start = 0;
  while (true) {
    const auto slash = cell.find('/', start);
    const auto part = parse_finite_double(cell.substr(start, slash - start));
    if (!part) throw bad("has a part that is not a number");
    parts.push_back(*part);
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  if (parts.size() != 3) throw bad("needs exactly three parts");
  if (!(parts[1] <= parts[0] && parts[0] <= parts[2])) throw bad("is not lower <= mean <= upper");
  if (parts[0] == 0.0) return Measurement::failure();
  return Measurement::with_interval(parts[0], parts[1], parts[2]);
}

}  // namespace

std::vector<CandidateScore> read_and_score_candidates(
    const std::string& path, const std::vector<DefaultInterval>& references) {
  const CsvFile file = read_csv(path);
  if (file.rows.size() < 2) {
    throw InputError(path, 0, "expected a header config,<sequence>,... and one row per config");
  }
  const auto& header = file.rows.front();
  // Map each reference sequence to its column; every header sequence must be a reference.
  std::vector<std::size_t> column_of(references.size(), 0);
  std::vector<bool> found(references.size(), false);
  for (std::size_t c = 1; c < header.fields.size(); ++c) {
    const auto it = std::find_if(references.begin(), references.end(),
                                 [&](const auto& r) { return r.sequence == header.fields[c]; });
    if (it == references.end()) {
      throw InputError(
          path, header.line,
          fmt::format("column '{}' is not a sequence of the default table", header.fields[c]));
    }
    const auto index = static_cast<std::size_t>(it - references.begin());
    if (found[index]) {
      throw InputError(path, header.line, fmt::format("column '{}' twice", header.fields[c]));
    }
    found[index] = true;
    column_of[index] = c;
  }
  for (std::size_t i = 0; i < references.size(); ++i) {
    if (!found[i]) {
      throw InputError(
          path, header.line,
          fmt::format("no column for sequence '{}' of the default table", references[i].sequence));
    }
  }
  std::vector<CandidateScore> scores;
  for (std::size_t r = 1; r < file.rows.size(); ++r) {
    const auto& row = file.rows[r];
    if (row.fields.size() > header.fields.size()) {
      throw InputError(
          path, row.line,
          fmt::format("{} cells but the header has {}", row.fields.size(), header.fields.size()));
    }
    std::vector<Measurement> measurements;
    for (std::size_t i = 0; i < references.size(); ++i) {
      measurements.push_back(parse_cell(file, row, column_of[i], references[i].sequence));
    }
    const std::string name = row.fields[0].empty() ? fmt::format("row{}", row.line) : row.fields[0];
    scores.push_back(score_candidate(name, std::move(measurements), references));
  }
  return scores;
}

std::vector<analysis::SweepObservation> read_sweep(const std::string& path) {
  const CsvFile file = read_csv(path);
  std::vector<analysis::SweepObservation> runs;
  for (std::size_t r = 0; r < file.rows.size(); ++r) {
    const auto& row = file.rows[r];
    if (r == 0 && looks_like_header(row)) continue;
    if (row.fields.size() != 3) {
      throw InputError(path, row.line,
                       fmt::format("{} columns: expected parameter,value,ATE", row.fields.size()));
    }
    analysis::SweepObservation run;
    run.parameter = row.fields[0];
    if (run.parameter.empty()) throw InputError(path, row.line, "empty parameter name");
    run.value = number_at(file, row, 1, "value");
    const std::string& ate = row.fields[2];
    if (!ate.empty() && lower_case(ate) != "failed") {
      run.ate = number_at(file, row, 2, "ATE");
      if (*run.ate < 0) throw InputError(path, row.line, "ATE is negative");
      // The thesis wrote a failed run as ATE 0; no real trajectory has exactly zero error.
      if (*run.ate == 0.0) run.ate.reset();
    }
    runs.push_back(run);
  }
  if (runs.empty()) throw InputError(path, 0, "no rows: expected parameter,value,ATE");
  return runs;
}

}  // namespace slamtune::method
