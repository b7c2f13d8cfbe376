#include "dataset/stereo_sequence.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "dataset/asl_sequence.hpp"

namespace slamtune::dataset {
namespace fs = std::filesystem;
namespace {

// Indices of files named <digits>.png with exactly `digits` digits in `folder`.
std::vector<std::size_t> numbered_pngs(const fs::path& folder, std::size_t digits) {
  std::vector<std::size_t> indices;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const auto name = entry.path().filename().string();
    if (name.size() != digits + 4 || !name.ends_with(".png")) continue;
    const auto stem = std::string_view(name).substr(0, digits);
    if (!std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    indices.push_back(static_cast<std::size_t>(*parse_int64(stem)));
  }
  if (error)
    throw InputError(folder.string(), 0, "cannot list the image folder: " + error.message());
  std::sort(indices.begin(), indices.end());
  return indices;
}

fs::path numbered_file(const fs::path& folder, std::size_t index, int digits) {
  return folder / fmt::format("{:0{}d}.png", index, digits);
}

// Counts frames 0..N-1 in both folders; a gap or a count mismatch is an error naming the file.
std::size_t count_stereo_frames(const fs::path& left, const fs::path& right, int digits) {
  const auto l = numbered_pngs(left, static_cast<std::size_t>(digits));
  const auto r = numbered_pngs(right, static_cast<std::size_t>(digits));
  if (l.empty())
    throw InputError(left.string(), 0,
                     "no images named like " + numbered_file(left, 0, digits).filename().string());
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l[i] != i)
      throw InputError(numbered_file(left, i, digits).string(), 0,
                       "missing image: left frames must be numbered 0..N-1 without gaps");
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r[i] != i)
      throw InputError(numbered_file(right, i, digits).string(), 0,
                       "missing image: right frames must be numbered 0..N-1 without gaps");
  if (l.size() != r.size()) {
    const auto& shorter = l.size() < r.size() ? left : right;
    throw InputError(shorter.string(), 0,
                     fmt::format("left/right image counts differ: {} left, {} right ({} has fewer)",
                                 l.size(), r.size(), shorter.string()));
  }
  return l.size();
}

std::vector<double> read_odometry_times(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open the timestamps file");
  std::vector<double> times;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream tokens(line);
    std::string token;
    if (!(tokens >> token)) continue;
    const auto value = parse_finite_double(token);
    if (!value)
      throw InputError(file.string(), number, fmt::format("'{}' is not a time in seconds", token));
    times.push_back(*value);
  }
  return times;
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's civil-calendar formula).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

// "2011-09-26 13:02:25.967790592" -> seconds since the epoch, split into whole seconds and
// fraction so that differences keep nanosecond precision.
std::pair<std::int64_t, double> parse_date_time(const std::string& text, const fs::path& file,
                                                std::size_t line) {
  const auto fail = [&]() -> std::pair<std::int64_t, double> {
    throw InputError(
        file.string(), line,
        fmt::format("'{}' is not a date-time like 2011-09-26 13:02:25.967790592", text));
  };
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != ' ' || text[13] != ':' ||
      text[16] != ':')
    return fail();
  const auto num = [&](std::size_t pos, std::size_t len) {
    const auto v = parse_int64(std::string_view(text).substr(pos, len));
    if (!v) fail();
    return *v;
  };
  const auto year = num(0, 4), month = num(5, 2), day = num(8, 2);
  const auto hour = num(11, 2), minute = num(14, 2);
  const auto seconds = parse_finite_double(std::string_view(text).substr(17));
  if (!seconds || month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59)
    fail();
  const std::int64_t whole =
      days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day)) * 86400 +
      hour * 3600 + minute * 60;
  return {whole, *seconds};
}

std::vector<double> read_raw_times(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open the timestamps file");
  std::vector<double> times;
  std::string line;
  std::size_t number = 0;
  std::optional<std::pair<std::int64_t, double>> first;
  while (std::getline(in, line)) {
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    const auto t = parse_date_time(line, file, number);
    if (!first) first = t;
    times.push_back(static_cast<double>(t.first - first->first) + (t.second - first->second));
  }
  return times;
}

void check_times(const std::vector<double>& times, std::size_t frames, const fs::path& file) {
  if (times.size() != frames)
    throw InputError(file.string(), 0,
                     fmt::format("{} timestamps for {} stereo frames: one line per frame expected",
                                 times.size(), frames));
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      throw InputError(file.string(), i + 1, "timestamps must increase strictly");
}

std::optional<fs::path> find_ground_truth(const fs::path& folder) {
  const auto name = fs::absolute(folder).lexically_normal().filename();
  std::vector<fs::path> candidates{folder / "poses.txt"};
  if (!name.empty()) {
    const auto file = name.string() + ".txt";
    candidates.push_back(folder / ".." / "poses" / file);
    candidates.push_back(folder / ".." / ".." / "poses" / file);  // dataset/sequences/NN
  }
  for (const auto& c : candidates)
    if (fs::is_regular_file(c)) return c.lexically_normal();
  return std::nullopt;
}

}  // namespace

std::string to_string(SequenceLayout layout) {
  switch (layout) {
    case SequenceLayout::kitti_raw:
      return "kitti-raw";
    case SequenceLayout::asl:
      return "asl";
    case SequenceLayout::kitti_odometry:
      break;
  }
  return "kitti-odometry";
}

std::pair<int, int> png_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open the image");
  std::array<unsigned char, 24> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  static constexpr std::array<unsigned char, 8> kSignature{0x89, 'P',  'N',  'G',
                                                           0x0D, 0x0A, 0x1A, 0x0A};
  if (in.gcount() != 24 || !std::equal(kSignature.begin(), kSignature.end(), header.begin()))
    throw InputError(file.string(), 0, "not a PNG image");
  const auto be32 = [&](std::size_t at) {
    return static_cast<int>((std::uint32_t{header[at]} << 24) |
                            (std::uint32_t{header[at + 1]} << 16) |
                            (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]});
  };
  return {be32(16), be32(20)};
}

StereoSequence open_stereo_sequence(const fs::path& folder, const FrameRangeSpec& range,
                                    const SequenceOptions& options) {
  if (!fs::is_directory(folder))
    throw InputError(folder.string(), 0, "the sequence folder does not exist");
  if (is_asl_folder(folder)) return open_asl_sequence(folder, range, options);
  StereoSequence seq;
  seq.path = folder;
  fs::path left_dir, right_dir, times_file;
  int digits = 6;
  if (fs::is_directory(folder / "image_0")) {
    seq.layout = SequenceLayout::kitti_odometry;
    left_dir = folder / "image_0";
    right_dir = folder / "image_1";
    seq.calibration_file = folder / "calib.txt";
    times_file = folder / "times.txt";
  } else if (fs::is_directory(folder / "image_00" / "data")) {
    seq.layout = SequenceLayout::kitti_raw;
    left_dir = folder / "image_00" / "data";
    right_dir = folder / "image_01" / "data";
    seq.calibration_file = folder / "calib_cam_to_cam.txt";
    times_file = folder / "image_00" / "timestamps.txt";
    digits = 10;
  } else {
    throw InputError(
        folder.string(), 0,
        "not a stereo sequence: expected image_0/ + image_1/ (KITTI odometry) or "
        "image_00/data/ + image_01/data/ (KITTI raw) or mav0/cam0/ + mav0/cam1/ (ASL: EuRoC, "
        "TUM-VI)");
  }
  if (!fs::is_directory(right_dir))
    throw InputError(right_dir.string(), 0, "the right-image folder does not exist");
  if (!fs::is_regular_file(seq.calibration_file))
    throw InputError(seq.calibration_file.string(), 0, "the calibration file does not exist");

  seq.calibration = seq.layout == SequenceLayout::kitti_raw
                        ? read_kitti_raw_calibration(seq.calibration_file)
                        : read_kitti_odometry_calibration(seq.calibration_file);
  seq.total_frames = count_stereo_frames(left_dir, right_dir, digits);
  const auto all_times = seq.layout == SequenceLayout::kitti_raw ? read_raw_times(times_file)
                                                                 : read_odometry_times(times_file);
  check_times(all_times, seq.total_frames, times_file);
  seq.range = resolve_frame_range(range, seq.total_frames, folder.string());

  for (std::size_t i = seq.range.begin; i < seq.range.end; ++i) {
    seq.left_images.push_back(numbered_file(left_dir, i, digits));
    seq.right_images.push_back(numbered_file(right_dir, i, digits));
    seq.times.push_back(all_times[i]);
  }
  const auto [width, height] = png_size(seq.left_images.front());
  const auto [rw, rh] = png_size(seq.right_images.front());
  if (rw != width || rh != height)
    throw InputError(seq.right_images.front().string(), 0,
                     fmt::format("right image is {}x{}, left is {}x{}: sizes must match", rw, rh,
                                 width, height));
  seq.calibration.width = width;
  seq.calibration.height = height;
  validate_calibration(seq.calibration, seq.calibration_file);
  seq.ground_truth = find_ground_truth(folder);
  return seq;
}

}  // namespace slamtune::dataset
