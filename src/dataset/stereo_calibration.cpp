#include "dataset/stereo_calibration.hpp"

#include <fmt/format.h>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune::dataset {
namespace {

struct Entry {
  std::vector<double> values;
  std::size_t line = 0;
};

// "KEY: v1 v2 ..." lines; lines whose values are not all numbers (calib_time: dates) are kept
// out, since a calibration key is only looked up when it must be numeric.
std::map<std::string, Entry> read_key_values(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open the calibration file");
  std::map<std::string, Entry> entries;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    Entry entry;
    entry.line = number;
    std::istringstream tokens(line.substr(colon + 1));
    std::string token;
    bool numeric = true;
    while (tokens >> token) {
      const auto value = parse_finite_double(token);
      if (!value) {
        numeric = false;
        break;
      }
      entry.values.push_back(*value);
    }
    if (numeric) entries[line.substr(0, colon)] = std::move(entry);
  }
  return entries;
}

const Entry& require(const std::map<std::string, Entry>& entries, const std::string& key,
                     std::size_t count, const std::filesystem::path& file) {
  const auto it = entries.find(key);
  if (it == entries.end())
    throw InputError(file.string(), 0,
                     fmt::format("no line '{}:' with {} numbers (needed for stereo)", key, count));
  if (it->second.values.size() != count)
    throw InputError(
        file.string(), it->second.line,
        fmt::format("'{}' has {} numbers, expected {}", key, it->second.values.size(), count));
  return it->second;
}

StereoCalibration from_projections(const Entry& left, const Entry& right,
                                   const std::filesystem::path& file) {
  StereoCalibration c;
  c.fx = left.values[0];
  c.cx = left.values[2];
  c.fy = left.values[5];
  c.cy = left.values[6];
  if (!(c.fx > 0.0))
    throw InputError(file.string(), left.line,
                     fmt::format("focal length fx = {} must be > 0", c.fx));
  if (std::abs(right.values[0] - c.fx) > 1e-6 * c.fx || std::abs(right.values[2] - c.cx) > 1e-3 ||
      std::abs(right.values[6] - c.cy) > 1e-3)
    throw InputError(file.string(), right.line,
                     "left and right projections differ in fx/cx/cy: the pair is not rectified");
  c.baseline = -right.values[3] / c.fx;
  return c;
}

}  // namespace

void validate_calibration(const StereoCalibration& c, const std::filesystem::path& source) {
  const auto fail = [&](const std::string& what) { throw InputError(source.string(), 0, what); };
  if (!(c.fx > 0.0) || !(c.fy > 0.0))
    fail(fmt::format("focal lengths fx = {}, fy = {} must be > 0", c.fx, c.fy));
  if (!(c.baseline > 0.0))
    fail(
        fmt::format("baseline = {} m must be > 0 (right camera to the right of the left one; "
                    "P1[0][3] must be negative)",
                    c.baseline));
  if (c.width > 0 && c.height > 0 &&
      (c.cx <= 0.0 || c.cx >= c.width || c.cy <= 0.0 || c.cy >= c.height))
    fail(fmt::format("principal point ({}, {}) lies outside the {}x{} image", c.cx, c.cy, c.width,
                     c.height));
}

StereoCalibration read_kitti_odometry_calibration(const std::filesystem::path& file) {
  const auto entries = read_key_values(file);
  const auto& p0 = require(entries, "P0", 12, file);
  const auto& p1 = require(entries, "P1", 12, file);
  auto c = from_projections(p0, p1, file);
  validate_calibration(c, file);
  return c;
}

StereoCalibration read_kitti_raw_calibration(const std::filesystem::path& file) {
  const auto entries = read_key_values(file);
  const auto& p0 = require(entries, "P_rect_00", 12, file);
  const auto& p1 = require(entries, "P_rect_01", 12, file);
  auto c = from_projections(p0, p1, file);
  if (const auto it = entries.find("S_rect_00");
      it != entries.end() && it->second.values.size() == 2) {
    c.width = static_cast<int>(std::lround(it->second.values[0]));
    c.height = static_cast<int>(std::lround(it->second.values[1]));
  }
  validate_calibration(c, file);
  return c;
}

}  // namespace slamtune::dataset
