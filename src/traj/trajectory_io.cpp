#include "traj/trajectory_io.hpp"

#include <fmt/format.h>

#include <sys/mman.h>
#include <algorithm>
#include <array>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "traj/rotation_projection.hpp"

namespace slamtune::traj {
namespace {

// Reads a text file in large blocks and hands out its lines with their 1-based numbers. Memory
// stays at one block however large the file is (a 1,000,000-pose KITTI file is 160 MB).
class BlockLineReader {
 public:
  // `block` bounds the memory; a smaller file gets a buffer of its own size.
  explicit BlockLineReader(const std::filesystem::path& file, std::size_t block = kBlockSize)
      : file_name_(file.string()) {
    // fopen opens a folder too, and its first read fails with a bare "read error".
    std::error_code folder_ec;
    if (std::filesystem::is_directory(file, folder_ec))
      throw InputError(file_name_, 0, "is a folder, not a trajectory file; name the file in it");
    handle_.reset(std::fopen(file_name_.c_str(), "rb"));
    if (!handle_) {
      throw InputError(
          file_name_, 0,
          fmt::format("cannot open the file ({}); check the path", std::strerror(errno)));
    }
    std::error_code ec;
    const auto file_size = std::filesystem::file_size(file, ec);
    file_size_ = ec ? 0 : static_cast<std::size_t>(file_size);
    capacity_ = ec ? block : std::clamp<std::size_t>(file_size_ + 1, 64, block);
    // Uninitialised on purpose: zero-filling megabytes costs more than parsing a small file.
    buffer_.reset(new char[capacity_]);
  }

  // The next line without its end-of-line characters; false at the end of the file.
  bool next(std::string_view& line) {
    while (true) {
      const char* begin = buffer_.get() + begin_;
      const char* end = buffer_.get() + end_;
      if (const void* newline = std::memchr(begin, '\n', static_cast<std::size_t>(end - begin))) {
        const auto* nl = static_cast<const char*>(newline);
        line = std::string_view(begin, static_cast<std::size_t>(nl - begin));
        begin_ = static_cast<std::size_t>(nl - buffer_.get()) + 1;
        return finish(line);
      }
      if (eof_) {
        if (begin_ == end_) return false;
        line = std::string_view(begin, end_ - begin_);
        begin_ = end_;
        return finish(line);
      }
      refill();
    }
  }

  std::size_t line_number() const { return line_number_; }
  // Lines the file will have if they are all about as long as `line`: a reservation hint that
  // saves the vectors' regrowth (and its page faults) on large files.
  std::size_t expected_lines(std::string_view line) const {
    return static_cast<std::size_t>(static_cast<double>(file_size_) /
                                    static_cast<double>(line.size() + 1) * 1.05) +
           16;
  }
  const std::string& file_name() const { return file_name_; }

 private:
  static constexpr std::size_t kBlockSize = std::size_t{1} << 22;  // 4 MiB

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  bool finish(std::string_view& line) {
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  }

  void refill() {
    // Keep the unfinished line, move it to the front and read behind it; grow when one line
    // is longer than the whole buffer.
    const std::size_t remaining = end_ - begin_;
    if (begin_ > 0 && remaining > 0) std::memmove(buffer_.get(), buffer_.get() + begin_, remaining);
    begin_ = 0;
    end_ = remaining;
    if (end_ == capacity_) {
      std::unique_ptr<char[]> larger(new char[2 * capacity_]);
      std::memcpy(larger.get(), buffer_.get(), end_);
      buffer_ = std::move(larger);
      capacity_ *= 2;
    }
    const std::size_t got = std::fread(buffer_.get() + end_, 1, capacity_ - end_, handle_.get());
    end_ += got;
    if (got == 0) {
      if (std::ferror(handle_.get())) {
        throw InputError(file_name_, line_number_ + 1, "read error; check the file");
      }
      eof_ = true;
    }
  }

  std::string file_name_;
  std::unique_ptr<std::FILE, FileCloser> handle_;
  std::unique_ptr<char[]> buffer_;
  std::size_t capacity_ = 0;
  std::size_t file_size_ = 0;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  std::size_t line_number_ = 0;
  bool eof_ = false;
};

// Asks for transparent huge pages on a large reserved vector before it is filled: one fault per
// 2 MiB instead of per 4 KiB. On a million-pose file first-touch page faults otherwise cost
// about as much as the parsing. Advisory only; nothing changes where THP is off.
template <typename T>
void advise_huge_pages(std::vector<T>& v) {
  constexpr std::uintptr_t kPage = 4096;
  const std::size_t bytes = v.capacity() * sizeof(T);
  if (bytes < (std::size_t{8} << 20)) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kPage - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

void reserve_large(Trajectory& t, std::size_t n, bool with_stamps, bool with_orientations) {
  if (with_stamps) t.stamps.reserve(n);
  t.positions.reserve(n);
  if (with_orientations) t.orientations.reserve(n);
  advise_huge_pages(t.positions);
  advise_huge_pages(t.orientations);
  if (with_stamps) advise_huge_pages(t.stamps);
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\v' || c == '\f';
}

constexpr std::size_t kMaxTokens = 32;
struct Tokens {
  std::array<std::string_view, kMaxTokens> items;
  std::size_t count = 0;  // may exceed kMaxTokens; only the first kMaxTokens are kept
  bool has_comma = false;
};

// Splits on whitespace and commas (TUM allows either; EuRoC uses ", ").
Tokens tokenize(std::string_view line) {
  Tokens tokens;
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    while (i < n && is_separator(line[i])) {
      tokens.has_comma |= line[i] == ',';
      ++i;
    }
    if (i >= n) break;
    const std::size_t start = i;
    while (i < n && !is_separator(line[i])) ++i;
    if (tokens.count < kMaxTokens) tokens.items[tokens.count] = line.substr(start, i - start);
    ++tokens.count;
  }
  return tokens;
}

// The common case in one pass: exactly `expected` finite plain numbers separated by whitespace
// or commas. Anything else (text, NaN, a '+' sign, too few or too many values) returns false and
// the caller takes the slow path, which finds and names the problem.
bool parse_numbers_fast(std::string_view line, double* out, std::size_t expected) {
  const char* p = line.data();
  const char* const end = p + line.size();
  std::size_t count = 0;
  while (true) {
    while (p < end && is_separator(*p)) ++p;
    if (p == end) break;
    if (count == expected) return false;
    const auto [next, ec] = std::from_chars(p, end, out[count]);
    if (ec != std::errc{} || (next < end && !is_separator(*next)) || !std::isfinite(out[count]))
      return false;
    ++count;
    p = next;
  }
  return count == expected;
}

// A line that carries no data: blank or a '#' comment.
bool is_skippable(std::string_view line) {
  for (const char c : line) {
    if (c == '#') return true;
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

double parse_value(const Tokens& tokens, std::size_t index, const BlockLineReader& reader) {
  const std::string_view token = tokens.items[index];
  if (const auto value = parse_double(token)) {
    if (std::isfinite(*value)) return *value;
    throw InputError(reader.file_name(), reader.line_number(),
                     fmt::format("value {} of the line is '{}'; every value must be a finite "
                                 "number",
                                 index + 1, token));
  }
  throw InputError(reader.file_name(), reader.line_number(),
                   fmt::format("value {} of the line, '{}', is not a number; write a plain "
                               "decimal number there",
                               index + 1, token));
}

std::string_view format_name(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kitti:
      return "KITTI";
    case TrajectoryFormat::tum:
      return "TUM";
    case TrajectoryFormat::euroc:
      return "EuRoC";
    case TrajectoryFormat::automatic:
      break;
  }
  return "auto";
}

[[noreturn]] void throw_column_count(const BlockLineReader& reader, std::size_t count,
                                     TrajectoryFormat format) {
  std::string expected;
  switch (format) {
    case TrajectoryFormat::kitti:
      expected = "12 values (row-major 3x4 [R|t])";
      break;
    case TrajectoryFormat::tum:
      expected = "8 values (t x y z qx qy qz qw)";
      break;
    default:
      expected = "at least 8 values (t[ns] x y z qw qx qy qz ...)";
      break;
  }
  throw InputError(reader.file_name(), reader.line_number(),
                   fmt::format("{} values on the line, but a {} line has {}; fix the line or "
                               "give the right format",
                               count, format_name(format), expected));
}

Eigen::Quaterniond unit_quaternion(double w, double x, double y, double z,
                                   const BlockLineReader& reader) {
  Eigen::Quaterniond q(w, x, y, z);
  // stableNorm: a component near the largest double (1e308) squares to infinity in norm(), and
  // the quaternion divided by it would be zero (fuzz_trajectory's round trip found one).
  const double norm = q.coeffs().stableNorm();
  if (!(norm > 1e-12)) {
    throw InputError(reader.file_name(), reader.line_number(),
                     "the quaternion is zero; write a unit quaternion (for no rotation: qx qy qz "
                     "qw = 0 0 0 1)");
  }
  q.coeffs() /= norm;
  return q;
}

// Stamps must not decrease. Equal stamps are kept by default, as evo keeps them (each duplicate
// is a pose of its own and may match a reference pose again); with `drop_duplicates` only the
// first pose of each stamp is kept. Either way one warning says how many there were.
class StampChecker {
 public:
  explicit StampChecker(bool drop_duplicates) : drop_duplicates_(drop_duplicates) {}

  // True when the pose at this stamp is to be kept.
  bool accept(double stamp, const std::string& file, std::size_t line, const std::string& what) {
    if (has_previous_) {
      if (stamp < previous_) {
        throw InputError(file, line,
                         fmt::format("{} {} is earlier than the previous one ({}); poses must be "
                                     "sorted by increasing time",
                                     what, stamp, previous_));
      }
      if (stamp == previous_) {
        if (duplicates_ == 0) first_duplicate_line_ = line;
        ++duplicates_;
        return !drop_duplicates_;
      }
    }
    previous_ = stamp;
    has_previous_ = true;
    return true;
  }

  void report(const std::string& file, const WarningSink& warn) const {
    if (duplicates_ == 0 || !warn) return;
    const char* plural = duplicates_ == 1 ? "" : "s";
    warn(drop_duplicates_
             ? fmt::format("{}: {} pose{} with a duplicated timestamp dropped (first on line {}); "
                           "the first pose of each timestamp is kept",
                           file, duplicates_, plural, first_duplicate_line_)
             : fmt::format("{}: {} pose{} repeat the previous pose's timestamp (first on line {}); "
                           "kept, as evo keeps them (--drop-duplicate-stamps keeps only the "
                           "first pose of each timestamp)",
                           file, duplicates_, plural, first_duplicate_line_));
  }

 private:
  bool drop_duplicates_ = false;
  double previous_ = 0.0;
  bool has_previous_ = false;
  std::size_t duplicates_ = 0;
  std::size_t first_duplicate_line_ = 0;
};

bool looks_like_header(const Tokens& tokens) {
  return tokens.count > 0 && !parse_double(tokens.items[0]).has_value();
}

void require_poses(const Trajectory& trajectory, const BlockLineReader& reader) {
  if (trajectory.empty()) {
    throw InputError(reader.file_name(), 0,
                     "no poses: the file is empty or holds only comments; give one pose per line");
  }
}

Trajectory read_kitti(const std::filesystem::path& file, bool keep_file_rotations,
                      bool positions_only) {
  BlockLineReader reader(file);
  Trajectory trajectory;
  std::string_view line;
  while (reader.next(line)) {
    std::array<double, 12> v{};
    if (!parse_numbers_fast(line, v.data(), 12)) {
      if (is_skippable(line)) continue;
      const Tokens tokens = tokenize(line);
      if (tokens.count != 12) throw_column_count(reader, tokens.count, TrajectoryFormat::kitti);
      for (std::size_t i = 0; i < 12; ++i) v[i] = parse_value(tokens, i, reader);
    }
    if (trajectory.empty()) {
      const std::size_t n = reader.expected_lines(line);
      reserve_large(trajectory, n, false, !positions_only);
      if (keep_file_rotations) trajectory.file_rotations.reserve(n);
    }
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    // nearest_rotation's own validity test, so positions-only reads reject the same lines.
    if (!is_proper_rotation_candidate(m)) {
      throw InputError(reader.file_name(), reader.line_number(),
                       "the 3x3 rotation part is singular or a reflection (determinant <= 0); "
                       "write a rotation matrix");
    }
    trajectory.positions.emplace_back(v[3], v[7], v[11]);
    if (!positions_only) trajectory.orientations.push_back(*nearest_rotation(m));
    if (keep_file_rotations) trajectory.file_rotations.push_back(m);
  }
  require_poses(trajectory, reader);
  return trajectory;
}

struct StampLines {
  std::vector<double> stamps;
  std::vector<std::size_t> lines;
};

StampLines read_times(const std::filesystem::path& file) {
  BlockLineReader reader(file);
  StampLines times;
  std::string_view line;
  while (reader.next(line)) {
    if (is_skippable(line)) continue;
    const Tokens tokens = tokenize(line);
    if (tokens.count != 1) {
      throw InputError(reader.file_name(), reader.line_number(),
                       fmt::format("{} values on the line; a times file has one timestamp "
                                   "(seconds) per line",
                                   tokens.count));
    }
    times.stamps.push_back(parse_value(tokens, 0, reader));
    times.lines.push_back(reader.line_number());
  }
  if (times.stamps.empty()) {
    throw InputError(reader.file_name(), 0,
                     "no timestamps: the file is empty or holds only comments; give one "
                     "timestamp per pose");
  }
  return times;
}

// Attaches the stamps of a times file to a KITTI trajectory, applying the same rules as a
// stamped format (not decreasing; duplicates kept or dropped, with a warning).
void attach_times(Trajectory& trajectory, const std::filesystem::path& times_file,
                  const std::filesystem::path& pose_file, const WarningSink& warn,
                  bool drop_duplicates) {
  const StampLines times = read_times(times_file);
  if (times.stamps.size() != trajectory.size()) {
    throw InputError(times_file.string(), 0,
                     fmt::format("{} timestamps for {} poses in {}; give one timestamp per pose",
                                 times.stamps.size(), trajectory.size(), pose_file.string()));
  }
  StampChecker checker(drop_duplicates);
  Trajectory kept;
  kept.stamps.reserve(trajectory.size());
  kept.positions.reserve(trajectory.size());
  if (trajectory.has_orientations()) kept.orientations.reserve(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (checker.accept(times.stamps[i], times_file.string(), times.lines[i], "timestamp")) {
      kept.stamps.push_back(times.stamps[i]);
      kept.positions.push_back(trajectory.positions[i]);
      if (trajectory.has_orientations()) kept.orientations.push_back(trajectory.orientations[i]);
      if (trajectory.has_file_rotations())
        kept.file_rotations.push_back(trajectory.file_rotations[i]);
    }
  }
  checker.report(times_file.string(), warn);
  trajectory = std::move(kept);
}

Trajectory read_stamped(const std::filesystem::path& file, TrajectoryFormat format,
                        const WarningSink& warn, bool positions_only, bool drop_duplicates) {
  const bool euroc = format == TrajectoryFormat::euroc;
  BlockLineReader reader(file);
  Trajectory trajectory;
  StampChecker checker(drop_duplicates);
  std::string_view line;
  bool first_line = true;
  while (reader.next(line)) {
    std::array<double, 8> v{};
    if (euroc || !parse_numbers_fast(line, v.data(), 8)) {
      if (is_skippable(line)) continue;
      const Tokens tokens = tokenize(line);
      // EuRoC files start with a header; some writers drop its leading '#'.
      if (euroc && first_line && looks_like_header(tokens)) {
        first_line = false;
        continue;
      }
      if (euroc ? tokens.count < 8 : tokens.count != 8)
        throw_column_count(reader, tokens.count, format);
      for (std::size_t i = 0; i < 8; ++i) v[i] = parse_value(tokens, i, reader);
    }
    first_line = false;
    if (trajectory.empty()) {
      reserve_large(trajectory, reader.expected_lines(line), true, !positions_only);
    }
    const double stamp = euroc ? v[0] / 1e9 : v[0];
    const Eigen::Quaterniond q = euroc ? unit_quaternion(v[4], v[5], v[6], v[7], reader)
                                       : unit_quaternion(v[7], v[4], v[5], v[6], reader);
    if (!checker.accept(stamp, reader.file_name(), reader.line_number(), "timestamp")) continue;
    trajectory.stamps.push_back(stamp);
    trajectory.positions.emplace_back(v[1], v[2], v[3]);
    if (!positions_only) trajectory.orientations.push_back(q);
  }
  require_poses(trajectory, reader);
  checker.report(reader.file_name(), warn);
  return trajectory;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_integer_token(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

}  // namespace

TrajectoryFormat parse_format(std::string_view text, const std::string& option) {
  const std::string name = lower(text);
  if (name == "auto" || name == "automatic") return TrajectoryFormat::automatic;
  if (name == "kitti") return TrajectoryFormat::kitti;
  if (name == "tum") return TrajectoryFormat::tum;
  if (name == "euroc") return TrajectoryFormat::euroc;
  throw InputError(
      option, 0,
      fmt::format("unknown trajectory format '{}'; use auto, kitti, tum or euroc", text));
}

std::string_view to_string(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kitti:
      return "kitti";
    case TrajectoryFormat::tum:
      return "tum";
    case TrajectoryFormat::euroc:
      return "euroc";
    case TrajectoryFormat::automatic:
      break;
  }
  return "auto";
}

TrajectoryFormat detect_format(const std::filesystem::path& file) {
  BlockLineReader reader(file, std::size_t{1} << 16);  // the first lines decide
  std::string_view line;
  bool euroc_header = false;
  bool first_line = true;
  while (reader.next(line)) {
    if (is_skippable(line)) {
      const std::string text = lower(line);
      // EuRoC's header: "#timestamp [ns],p_RS_R_x [m],...,q_RS_w [],..."
      if (text.find("[ns]") != std::string::npos || text.find("q_rs_w") != std::string::npos)
        euroc_header = true;
      if (!text.empty()) first_line = false;
      continue;
    }
    const Tokens tokens = tokenize(line);
    if (first_line && looks_like_header(tokens)) {
      const std::string text = lower(line);
      if (text.find("timestamp") != std::string::npos && tokens.has_comma) {
        euroc_header = true;
        first_line = false;
        continue;
      }
    }
    if (tokens.count == 12 && !euroc_header) return TrajectoryFormat::kitti;
    const bool ns_stamp =
        is_integer_token(tokens.items[0]) && parse_double(tokens.items[0]).value_or(0.0) >= 1e12;
    if (tokens.count >= 8 && (euroc_header || (tokens.has_comma && ns_stamp)))
      return TrajectoryFormat::euroc;
    if (tokens.count == 8) return TrajectoryFormat::tum;
    throw InputError(reader.file_name(), reader.line_number(),
                     fmt::format("cannot tell the trajectory format from {} values on the line "
                                 "(KITTI has 12, TUM 8, EuRoC CSV at least 8 with a ns "
                                 "timestamp); fix the file or give the format explicitly",
                                 tokens.count));
  }
  throw InputError(reader.file_name(), 0,
                   "no poses: the file is empty or holds only comments; give one pose per line");
}

void warn_on_stderr(const std::string& message) {
  std::cerr << "slamtune: warning: " << message << "\n";
}

Trajectory read_trajectory(const std::filesystem::path& file, const ReadOptions& options) {
  TrajectoryFormat format = options.format;
  if (format == TrajectoryFormat::automatic) format = detect_format(file);
  if (format == TrajectoryFormat::kitti) {
    Trajectory trajectory = read_kitti(file, options.keep_file_rotations, options.positions_only);
    if (options.times)
      attach_times(trajectory, *options.times, file, options.warn, options.drop_duplicate_stamps);
    return trajectory;
  }
  if (options.times) {
    throw InputError(options.times->string(), 0,
                     fmt::format("{} is a {} file with its own timestamps; a times file only "
                                 "goes with KITTI poses",
                                 file.string(), format_name(format)));
  }
  return read_stamped(file, format, options.warn, options.positions_only,
                      options.drop_duplicate_stamps);
}

Trajectory read_trajectory(const std::filesystem::path& file, TrajectoryFormat format,
                           const std::optional<std::filesystem::path>& times,
                           const WarningSink& warn) {
  ReadOptions options;
  options.format = format;
  options.times = times;
  options.warn = warn;
  return read_trajectory(file, options);
}

namespace {

struct OutputFile {
  explicit OutputFile(const std::filesystem::path& file) : name(file.string()) {
    handle.reset(std::fopen(name.c_str(), "wb"));
    if (!handle) {
      throw InputError(name, 0,
                       fmt::format("cannot write the file ({}); check the folder exists and is "
                                   "writable",
                                   std::strerror(errno)));
    }
  }
  void write(const fmt::memory_buffer& buffer) {
    if (std::fwrite(buffer.data(), 1, buffer.size(), handle.get()) != buffer.size()) {
      throw InputError(name, 0, "write failed; check the disk space");
    }
  }
  void close() {
    if (std::fclose(handle.release()) != 0) throw InputError(name, 0, "write failed on close");
  }
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string name;
  std::unique_ptr<std::FILE, Closer> handle;
};

// Writes in chunks of about 1 MiB; numbers in their shortest round-trip form.
template <typename LineWriter>
void write_lines(const std::filesystem::path& file, std::size_t count, LineWriter&& line) {
  OutputFile out(file);
  fmt::memory_buffer buffer;
  for (std::size_t i = 0; i < count; ++i) {
    line(buffer, i);
    if (buffer.size() > (std::size_t{1} << 20)) {
      out.write(buffer);
      buffer.clear();
    }
  }
  out.write(buffer);
  out.close();
}

}  // namespace

void write_kitti(const Trajectory& trajectory, const std::filesystem::path& file) {
  write_lines(file, trajectory.size(), [&](fmt::memory_buffer& b, std::size_t i) {
    const Eigen::Matrix3d r = trajectory.orientations[i].toRotationMatrix();
    const Eigen::Vector3d& t = trajectory.positions[i];
    fmt::format_to(std::back_inserter(b), "{} {} {} {} {} {} {} {} {} {} {} {}\n", r(0, 0), r(0, 1),
                   r(0, 2), t.x(), r(1, 0), r(1, 1), r(1, 2), t.y(), r(2, 0), r(2, 1), r(2, 2),
                   t.z());
  });
}

void write_tum(const Trajectory& trajectory, const std::filesystem::path& file) {
  write_lines(file, trajectory.size(), [&](fmt::memory_buffer& b, std::size_t i) {
    const double stamp = trajectory.has_stamps() ? trajectory.stamps[i] : static_cast<double>(i);
    const Eigen::Vector3d& t = trajectory.positions[i];
    const Eigen::Quaterniond& q = trajectory.orientations[i];
    fmt::format_to(std::back_inserter(b), "{} {} {} {} {} {} {} {}\n", stamp, t.x(), t.y(), t.z(),
                   q.x(), q.y(), q.z(), q.w());
  });
}

std::string nanoseconds_as_seconds(std::int64_t stamp_ns) {
  const bool negative = stamp_ns < 0;
  const auto magnitude = negative ? 0ULL - static_cast<unsigned long long>(stamp_ns)
                                  : static_cast<unsigned long long>(stamp_ns);
  return fmt::format("{}{}.{:09d}", negative ? "-" : "", magnitude / 1000000000ULL,
                     magnitude % 1000000000ULL);
}

void write_tum_nanoseconds(const Trajectory& trajectory, const std::vector<std::int64_t>& stamps_ns,
                           const std::filesystem::path& file) {
  if (stamps_ns.size() != trajectory.size())
    throw std::invalid_argument("write_tum_nanoseconds: one stamp per pose");
  write_lines(file, trajectory.size(), [&](fmt::memory_buffer& b, std::size_t i) {
    const Eigen::Vector3d& t = trajectory.positions[i];
    const Eigen::Quaterniond& q = trajectory.orientations[i];
    fmt::format_to(std::back_inserter(b), "{} {} {} {} {} {} {} {}\n",
                   nanoseconds_as_seconds(stamps_ns[i]), t.x(), t.y(), t.z(), q.x(), q.y(), q.z(),
                   q.w());
  });
}

void write_times(const Trajectory& trajectory, const std::filesystem::path& file) {
  write_lines(file, trajectory.size(), [&](fmt::memory_buffer& b, std::size_t i) {
    const double stamp = trajectory.has_stamps() ? trajectory.stamps[i] : static_cast<double>(i);
    fmt::format_to(std::back_inserter(b), "{}\n", stamp);
  });
}

}  // namespace slamtune::traj
