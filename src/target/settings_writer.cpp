#include "target/settings_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "core/input_error.hpp"
#include "core/input_lines.hpp"

namespace slamtune::target {
namespace {

// A value to replace: bytes [begin, end) of the text hold the old value of `key`.
struct Span {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::string key;
};

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_space(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_space(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits into lines keeping offsets; the line excludes '\n' (a '\r' stays, trimmed later).
struct Line {
  std::size_t offset = 0;
  std::string_view text;
};
std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto nl = text.find('\n', start);
    const auto end = nl == std::string_view::npos ? text.size() : nl;
    lines.push_back({start, text.substr(start, end - start)});
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  if (!lines.empty() && lines.back().text.empty() && lines.back().offset == text.size())
    lines.pop_back();
  return lines;
}

// End of a scalar value on a line: before an inline comment (" #") and trailing blanks. Quoted
// values end at their closing quote.
std::size_t value_end(std::string_view line, std::size_t begin, bool hash_comments,
                      bool semicolon_comments) {
  std::size_t end = line.size();
  if (begin < line.size() && (line[begin] == '"' || line[begin] == '\'')) {
    const char quote = line[begin];
    for (std::size_t i = begin + 1; i < line.size(); ++i) {
      if (quote == '"' && line[i] == '\\') {
        ++i;
        continue;
      }
      if (line[i] != quote) continue;
      // After the closing quote only spaces and a comment may follow: `key = "a" b` is no value
      // a reader agrees on, and patching it would drop the quotes and keep " b" (npos: the
      // caller rejects the line).
      std::size_t rest = i + 1;
      while (rest < line.size() && (is_space(line[rest]) || line[rest] == '\r')) ++rest;
      const bool comment = rest < line.size() && ((hash_comments && line[rest] == '#') ||
                                                  (semicolon_comments && line[rest] == ';'));
      if (rest < line.size() && !comment) return std::string_view::npos;
      return i + 1;
    }
    return line.size();
  }
  for (std::size_t i = begin; i < line.size(); ++i) {
    const bool comment_char =
        (hash_comments && line[i] == '#') || (semicolon_comments && line[i] == ';');
    if (comment_char && (i == begin || is_space(line[i - 1]))) {
      end = i;
      break;
    }
  }
  while (end > begin && (is_space(line[end - 1]) || line[end - 1] == '\r')) --end;
  return end;
}

[[noreturn]] void throw_text_after_quote(const std::string& source, std::size_t line) {
  throw InputError(source, line,
                   "text follows the closing quote of the value: quote the whole value, or put a "
                   "comment after a space");
}

bool yaml_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
         c == '/' || c == '[' || c == ']';
}

// YAML (plain or OpenCV): `key: value` lines, nesting by indentation.
std::vector<Span> scan_yaml(std::string_view text, const std::string& source) {
  std::vector<Span> spans;
  std::vector<std::pair<std::size_t, std::string>> parents;  // (indent, key)
  std::size_t line_number = 0;
  bool in_block_scalar = false;
  std::size_t block_indent = 0;
  for (const Line& line : split_lines(text)) {
    ++line_number;
    const std::string_view s = line.text;
    std::size_t indent = 0;
    while (indent < s.size() && is_space(s[indent])) ++indent;
    const std::string_view body = trim(s.substr(indent));
    if (in_block_scalar) {
      if (body.empty() || indent > block_indent) continue;
      in_block_scalar = false;
    }
    if (body.empty() || body.front() == '#' || body.front() == '%' || body.starts_with("---") ||
        body.starts_with("...") || body.front() == '-' || body.front() == '[' ||
        body.front() == '{' || body.front() == ']' || body.front() == '}')
      continue;
    // The key: quoted or a run of key characters, then ':'.
    std::size_t pos = indent;
    std::string key;
    if (s[pos] == '"' || s[pos] == '\'') {
      const char quote = s[pos];
      const auto close = s.find(quote, pos + 1);
      if (close == std::string_view::npos)
        throw InputError(source, line_number, "unterminated quoted key");
      key = std::string(s.substr(pos + 1, close - pos - 1));
      pos = close + 1;
    } else {
      while (pos < s.size() && yaml_key_char(s[pos])) ++pos;
      key = std::string(s.substr(indent, pos - indent));
    }
    while (pos < s.size() && is_space(s[pos])) ++pos;
    if (key.empty() || pos >= s.size() || s[pos] != ':') {
      // A continuation of a multi-line flow value (e.g. an opencv-matrix data list): not ours.
      continue;
    }
    ++pos;  // after ':' (OpenCV allows no space before the value: `Viewer.PointSize:2`)
    while (pos < s.size() && is_space(s[pos])) ++pos;
    while (!parents.empty() && parents.back().first >= indent) parents.pop_back();
    std::string path;
    for (const auto& [parent_indent, parent_key] : parents) path += parent_key + ".";
    path += key;
    const std::size_t end = value_end(s, pos, true, false);
    if (end == std::string_view::npos) throw_text_after_quote(source, line_number);
    const std::string_view value = s.substr(pos, end - pos);
    if (value.empty() || value.starts_with("!!") || value.starts_with("&")) {
      parents.emplace_back(indent, key);  // a nested mapping (or a tagged block) follows
      continue;
    }
    if (value == "|" || value == ">" || value.starts_with("|") || value.starts_with(">")) {
      in_block_scalar = true;
      block_indent = indent;
    }
    spans.push_back({line.offset + pos, line.offset + end, path});
  }
  return spans;
}

// INI: [section] then key = value (or key: value); addressed as section.key.
std::vector<Span> scan_ini(std::string_view text, const std::string& source, bool sections) {
  std::vector<Span> spans;
  std::string section;
  std::size_t line_number = 0;
  for (const Line& line : split_lines(text)) {
    ++line_number;
    const std::string_view s = line.text;
    std::size_t indent = 0;
    while (indent < s.size() && is_space(s[indent])) ++indent;
    const std::string_view body = trim(s.substr(indent));
    if (body.empty() || body.front() == '#' || body.front() == ';') continue;
    if (sections && body.front() == '[') {
      if (body.back() != ']')
        throw InputError(source, line_number, "section header must end with ']'");
      section = std::string(trim(body.substr(1, body.size() - 2)));
      continue;
    }
    const auto separator = s.find_first_of(sections ? "=:" : "=", indent);
    if (separator == std::string_view::npos)
      throw InputError(
          source, line_number,
          "expected 'key = value', a comment or a section; got '" + std::string(body) + "'");
    const std::string key(trim(s.substr(indent, separator - indent)));
    std::size_t pos = separator + 1;
    while (pos < s.size() && is_space(s[pos])) ++pos;
    const std::size_t end = value_end(s, pos, true, sections);
    if (end == std::string_view::npos) throw_text_after_quote(source, line_number);
    spans.push_back(
        {line.offset + pos, line.offset + end, section.empty() ? key : section + "." + key});
  }
  return spans;
}

// JSON: a small scanner that records the byte span of every scalar member value.
class JsonScanner {
 public:
  JsonScanner(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  std::vector<Span> scan() {
    skip_space();
    value("");
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    return spans_;
  }
  // Offset of the closing '}' of the root object (for appending keys).
  std::size_t root_close() const { return root_close_; }
  bool root_empty() const { return root_empty_; }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    const auto line =
        1 +
        static_cast<std::size_t>(std::count(
            text_.begin(), text_.begin() + static_cast<long>(std::min(pos_, text_.size())), '\n'));
    throw InputError(source_, line, message);
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  std::string string_token() {
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a string");
    const std::size_t begin = pos_;
    for (++pos_; pos_ < text_.size(); ++pos_) {
      if (text_[pos_] == '\\') {
        ++pos_;
        continue;
      }
      if (text_[pos_] == '"') {
        ++pos_;
        // A string JSON does not allow (a control character, a bad escape, bytes that are not
        // UTF-8) is the template's fault: say where, rather than let the parser's own error out.
        const auto token = text_.substr(begin, pos_ - begin);
        nlohmann::json parsed = nlohmann::json::parse(token, nullptr, false);
        if (parsed.is_discarded() || !parsed.is_string())
          fail("the string " + std::string(token.substr(0, 40)) + (token.size() > 40 ? "..." : "") +
               " is not valid JSON (control characters, a bad escape, or bytes that are not "
               "UTF-8)");
        return parsed.get<std::string>();
      }
    }
    fail("unterminated string");
  }
  void value(const std::string& path) {
    if (pos_ >= text_.size()) fail("unexpected end of file");
    const char c = text_[pos_];
    if (c == '{') return object(path);
    if (c == '[') return array();
    const std::size_t begin = pos_;
    if (c == '"') {
      string_token();
    } else {
      while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
             text_[pos_] != ',' && text_[pos_] != '}' && text_[pos_] != ']')
        ++pos_;
      if (pos_ == begin) fail("expected a value");
      if (!nlohmann::json::accept(text_.substr(begin, pos_ - begin)))
        fail("'" + std::string(text_.substr(begin, pos_ - begin)) + "' is not a JSON value");
    }
    if (!path.empty()) spans_.push_back({begin, pos_, path});
  }
  void object(const std::string& path) {
    const bool root = depth_ == 0;
    ++depth_;
    ++pos_;  // '{'
    skip_space();
    bool empty = true;
    while (pos_ < text_.size() && text_[pos_] != '}') {
      empty = false;
      const std::string key = string_token();
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != ':') fail("expected ':' after \"" + key + "\"");
      ++pos_;
      skip_space();
      value(path.empty() ? key : path + "." + key);
      after_member('}');
    }
    if (pos_ >= text_.size()) fail("unterminated object");
    if (root) {
      root_close_ = pos_;
      root_empty_ = empty;
    }
    ++pos_;
    --depth_;
  }
  // After a member of an object or array: a comma and the next member, or the closing bracket.
  void after_member(char close) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == ',') {
      ++pos_;
      skip_space();
    } else if (pos_ < text_.size() && text_[pos_] != close) {
      fail(std::string("expected ',' or '") + close + "'");
    }
  }
  void array() {
    ++depth_;
    ++pos_;
    skip_space();
    while (pos_ < text_.size() && text_[pos_] != ']') {
      // Elements of arrays are not addressable by a key; scan them without recording.
      const auto saved = spans_.size();
      value("#");
      spans_.resize(saved);
      after_member(']');
    }
    if (pos_ >= text_.size()) fail("unterminated array");
    ++pos_;
    --depth_;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::size_t root_close_ = std::string::npos;
  bool root_empty_ = true;
  std::vector<Span> spans_;
};

std::string quoted(const std::string& s) {
  try {
    return nlohmann::json(s).dump();
  } catch (const nlohmann::json::type_error&) {  // not UTF-8: no settings format can quote it
    throw InputError("config", 0,
                     "the value '" + s + "' is not UTF-8 text; a settings file cannot hold it");
  }
}

std::string appended_lines(SettingsFormat format, const Config& missing, std::string_view text) {
  std::string out;
  if (!text.empty() && text.back() != '\n') out += '\n';
  for (const auto& [key, value] : missing) {
    switch (format) {
      case SettingsFormat::opencv_yaml:
      case SettingsFormat::yaml:
        out += key + ": " + format_value(format, value) + "\n";
        break;
      case SettingsFormat::ini:  // placed by ini_with_missing_keys instead
      case SettingsFormat::key_value:
        out += key + "=" + format_value(format, value) + "\n";
        break;
      case SettingsFormat::json:
        break;
    }
  }
  return out;
}

// INI: a missing key goes where reading it back finds it. "section.key" into the block of a
// [section] the file has (the longest that prefixes the key), before the next header; any other
// key into the part before the first header, which is read without a section. Appended at the
// end, as other formats are, it would land in the last section and be another key.
std::string ini_with_missing_keys(std::string text, const Config& missing) {
  struct Block {
    std::string section;
    std::size_t end = 0;  // where the next header starts (or the end of the text)
  };
  std::vector<Block> blocks = {{"", text.size()}};
  for (const Line& line : split_lines(text)) {
    const std::string_view body = trim(line.text);
    if (body.size() < 2 || body.front() != '[' || body.back() != ']') continue;
    if (blocks.size() == 1) blocks.front().end = line.offset;
    if (blocks.size() > 1) blocks.back().end = line.offset;
    blocks.push_back({std::string(trim(body.substr(1, body.size() - 2))), text.size()});
  }
  std::vector<std::pair<std::size_t, std::string>> inserts;  // offset, lines
  for (const auto& [key, value] : missing) {
    const Block* into = &blocks.front();
    std::string name = key;
    for (const auto& block : blocks) {
      if (block.section.empty() || !key.starts_with(block.section + ".")) continue;
      if (into->section.size() < block.section.size()) {
        into = &block;
        name = key.substr(block.section.size() + 1);
      }
    }
    std::string line = std::move(name);
    line += '=';
    line += format_value(SettingsFormat::ini, value);
    line += '\n';
    inserts.emplace_back(into->end, std::move(line));
  }
  // From the last offset back, so that earlier offsets stay valid; keys of one block in order.
  std::stable_sort(inserts.begin(), inserts.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto it = inserts.begin(); it != inserts.end();) {
    const std::size_t at = it->first;
    // A key after a last line without its newline starts a line of its own.
    std::string lines(at > 0 && text[at - 1] != '\n' ? 1 : 0, '\n');
    for (; it != inserts.end() && it->first == at; ++it) lines += it->second;
    text.insert(at, lines);
  }
  return text;
}

}  // namespace

std::string_view to_string(SettingsFormat format) {
  switch (format) {
    case SettingsFormat::opencv_yaml:
      return "opencv-yaml";
    case SettingsFormat::yaml:
      return "yaml";
    case SettingsFormat::json:
      return "json";
    case SettingsFormat::ini:
      return "ini";
    case SettingsFormat::key_value:
      return "key-value";
  }
  return "unknown";
}

SettingsFormat parse_settings_format(std::string_view text, const std::string& source) {
  std::string word(text);
  std::replace(word.begin(), word.end(), '_', '-');
  for (const auto format : {SettingsFormat::opencv_yaml, SettingsFormat::yaml, SettingsFormat::json,
                            SettingsFormat::ini, SettingsFormat::key_value})
    if (to_string(format) == word) return format;
  throw InputError(source, 0,
                   "unknown settings format '" + std::string(text) +
                       "'; use opencv-yaml, yaml, json, ini or key-value");
}

SettingsFormat guess_settings_format(const std::filesystem::path& file, std::string_view content) {
  if (content.starts_with("%YAML:1.") || content.starts_with("%YAML 1.0"))
    return SettingsFormat::opencv_yaml;
  const std::string ext = file.extension().string();
  if (ext == ".json") return SettingsFormat::json;
  if (ext == ".ini" || ext == ".cfg") return SettingsFormat::ini;
  if (ext == ".yaml" || ext == ".yml") return SettingsFormat::yaml;
  return SettingsFormat::key_value;
}

std::string format_value(SettingsFormat format, const ParamValue& value) {
  if (const auto* d = std::get_if<double>(&value); d && !std::isfinite(*d))
    throw InputError("config", 0, "a settings file cannot hold a non-finite number");
  if (const auto* b = std::get_if<bool>(&value)) {
    if (format == SettingsFormat::opencv_yaml) return *b ? "1" : "0";  // FileStorage has no bool
    return *b ? "true" : "false";
  }
  if (const auto* s = std::get_if<std::string>(&value)) {
    switch (format) {
      case SettingsFormat::opencv_yaml:
      case SettingsFormat::yaml:
      case SettingsFormat::json:
        return quoted(*s);
      case SettingsFormat::ini:
      case SettingsFormat::key_value:
        return *s;
    }
  }
  return slamtune::to_string(value);
}

std::string patch_settings(std::string_view template_text, SettingsFormat format,
                           const Config& values, const std::string& source,
                           const PatchOptions& options) {
  std::vector<Span> spans;
  std::optional<JsonScanner> json;
  try {
    switch (format) {
      case SettingsFormat::opencv_yaml:
      case SettingsFormat::yaml:
        spans = scan_yaml(template_text, source);
        break;
      case SettingsFormat::ini:
        spans = scan_ini(template_text, source, true);
        break;
      case SettingsFormat::key_value:
        spans = scan_ini(template_text, source, false);
        break;
      case SettingsFormat::json:
        json.emplace(template_text, source);
        spans = json->scan();
        break;
    }
  } catch (const InputError& e) {
    // An unexpected end of the template (an unterminated string) is on its last line.
    throw within_lines(e, source, template_text);
  }
  std::set<std::string> found;
  std::vector<std::pair<Span, std::string>> edits;
  for (const Span& span : spans) {
    const auto it = values.find(span.key);
    if (it == values.end()) continue;
    found.insert(span.key);
    edits.emplace_back(span, format_value(format, it->second));
  }
  Config missing;
  for (const auto& [key, value] : values)
    if (!found.count(key)) missing[key] = value;
  if (!missing.empty() && !options.add_missing_keys)
    throw InputError(source, 0,
                     "has no key '" + missing.begin()->first +
                         "' to set; check the parameter name, or let slamtune append missing "
                         "keys (target option add_missing_keys: true)");

  std::string out;
  out.reserve(template_text.size() + 64);
  std::size_t copied = 0;
  std::sort(edits.begin(), edits.end(),
            [](const auto& a, const auto& b) { return a.first.begin < b.first.begin; });
  for (const auto& [span, text] : edits) {
    out.append(template_text.substr(copied, span.begin - copied));
    out += text;
    // An empty value right before a comment (`key: ;note`, `key: #note`) gets a space after
    // the new value, or the comment would be read as part of the value the next time.
    if (span.begin == span.end && span.end < template_text.size() &&
        !std::isspace(static_cast<unsigned char>(template_text[span.end])))
      out += ' ';
    copied = span.end;
  }
  if (format == SettingsFormat::json && !missing.empty()) {
    const std::size_t close = json->root_close();
    if (close == std::string::npos)
      throw InputError(source, 0, "the JSON root is not an object; cannot add keys");
    out.append(template_text.substr(copied, close - copied));
    copied = close;
    bool first = json->root_empty();
    for (const auto& [key, value] : missing) {
      out += first ? "\n  " : ",\n  ";
      out += quoted(key) + ": " + format_value(format, value);
      first = false;
    }
    out += "\n";
  }
  out.append(template_text.substr(copied));
  if (format == SettingsFormat::ini && !missing.empty()) return ini_with_missing_keys(out, missing);
  if (format != SettingsFormat::json && !missing.empty())
    out += appended_lines(format, missing, out);
  return out;
}

std::string write_settings(SettingsFormat format, const Config& values) {
  switch (format) {
    case SettingsFormat::opencv_yaml:
      return patch_settings("%YAML:1.0\n", format, values, "", {.add_missing_keys = true});
    case SettingsFormat::json:
      return patch_settings("{}\n", format, values, "", {.add_missing_keys = true});
    default:
      return patch_settings("", format, values, "", {.add_missing_keys = true});
  }
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot be read (missing or no permission)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  const auto temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + temporary + "'");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  std::filesystem::rename(temporary, file);
}

}  // namespace slamtune::target
