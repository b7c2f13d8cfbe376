#include "core/located_yaml.hpp"

#include <fmt/format.h>
#include <utf8cpp/utf8.h>

#include <algorithm>
#include <cctype>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune {
namespace {

constexpr std::size_t kMaxDepth = 64;

SourcePosition position_of(const YAML::Node& node) {
  const auto mark = node.Mark();
  if (mark.line < 0) return {};
  return {static_cast<std::size_t>(mark.line) + 1, static_cast<std::size_t>(mark.column) + 1};
}

// The YAML 1.2 core schema's reading of a plain scalar.
nlohmann::json plain_scalar(const std::string& word) {
  if (word.empty() || word == "~" || word == "null" || word == "Null" || word == "NULL")
    return nullptr;
  if (word == "true" || word == "True" || word == "TRUE") return true;
  if (word == "false" || word == "False" || word == "FALSE") return false;
  if (const auto i = parse_int64(word)) return *i;
  if (const auto d = parse_finite_double(word)) return *d;
  return word;
}

// JSON pointer escaping (RFC 6901): '~' as ~0, '/' as ~1.
std::string escape(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// pointer + "/" + token, built with += (GCC 12's -Wrestrict warns, wrongly, on the + chain).
std::string child_pointer(const std::string& pointer, const std::string& token) {
  std::string child = pointer;
  child += '/';
  child += token;
  return child;
}

// JSON text is UTF-8, and the schema checker counts characters on that promise (valijson
// reads past a string on a long run of continuation bytes): a scalar that is not UTF-8 is
// refused where it was written.
void require_utf8(const std::string& text, const SourcePosition& at, const std::string& source) {
  const auto bad = utf8::find_invalid(text.begin(), text.end());
  if (bad == text.end()) return;
  // The 20 bytes before it, widened to start on a character (they are valid: the bad byte is
  // the first).
  auto start = bad - std::min<std::ptrdiff_t>(bad - text.begin(), 20);
  while (start != text.begin() && (static_cast<unsigned char>(*start) & 0xC0) == 0x80) --start;
  throw InputError(source, at.line, at.column,
                   fmt::format("byte 0x{:02X} after '{}' is not UTF-8 text: save the file as "
                               "UTF-8 (YAML files are UTF-8)",
                               static_cast<unsigned char>(*bad), std::string(start, bad)));
}

class Locator {
 public:
  Locator(LocatedYaml& out, const std::string& source) : out_(out), source_(source) {}

  nlohmann::json convert(const YAML::Node& node, const std::string& pointer, std::size_t depth) {
    out_.values[pointer] = position_of(node);
    if (depth > kMaxDepth) {
      throw InputError(
          source_, position_of(node).line,
          fmt::format("nested more than {} levels deep: no slamtune file is", kMaxDepth));
    }
    switch (node.Type()) {
      case YAML::NodeType::Scalar:
        require_utf8(node.Scalar(), position_of(node), source_);
        // A quoted scalar has the tag "!", a plain one "?": only a plain one is typed.
        return node.Tag() == "!" ? nlohmann::json(node.Scalar()) : plain_scalar(node.Scalar());
      case YAML::NodeType::Sequence: {
        nlohmann::json list = nlohmann::json::array();
        std::size_t i = 0;
        for (const auto& item : node)
          list.push_back(convert(item, child_pointer(pointer, std::to_string(i++)), depth + 1));
        return list;
      }
      case YAML::NodeType::Map:
        return convert_map(node, pointer, depth);
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        return nullptr;
    }
    return nullptr;
  }

 private:
  nlohmann::json convert_map(const YAML::Node& node, const std::string& pointer,
                             std::size_t depth) {
    nlohmann::json map = nlohmann::json::object();
    for (const auto& entry : node) {
      // `{a: 1, {b: 2}}` makes a mapping a key: say so instead of a bad conversion later.
      if (!entry.first.IsScalar()) {
        throw InputError(source_, position_of(entry.first).line,
                         "a key must be a name, not a list or mapping (is a ':' or a 'name:' "
                         "missing?)");
      }
      const std::string key = entry.first.Scalar();
      require_utf8(key, position_of(entry.first), source_);
      const std::string child = child_pointer(pointer, escape(key));
      // YAML keys are unique, and yaml-cpp would answer the first while the schema saw the
      // last: a key given twice is refused, naming both places.
      if (map.contains(key)) {
        throw InputError(source_, position_of(entry.first).line, position_of(entry.first).column,
                         fmt::format("'{}' is given twice (first on line {}): keep one", key,
                                     out_.keys[child].line));
      }
      out_.keys[child] = position_of(entry.first);
      map[key] = convert(entry.second, child, depth + 1);
      // A null value has no mark of its own in yaml-cpp: it is where its key is.
      if (out_.values[child].line == 0) out_.values[child] = out_.keys[child];
    }
    return map;
  }

  LocatedYaml& out_;
  const std::string& source_;
};

}  // namespace

SourcePosition LocatedYaml::value_at(const std::string& pointer) const {
  // The nearest enclosing value that was written (a missing key is reported at its mapping).
  std::string p = pointer;
  while (true) {
    const auto it = values.find(p);
    if (it != values.end() && it->second.line > 0) return it->second;
    if (p.empty()) return {1, 1};
    p = p.substr(0, p.rfind('/'));
  }
}

SourcePosition LocatedYaml::key_at(const std::string& pointer) const {
  const auto it = keys.find(pointer);
  return it != keys.end() && it->second.line > 0 ? it->second : value_at(pointer);
}

LocatedYaml locate_yaml(const YAML::Node& document, const std::string& source) {
  LocatedYaml out;
  Locator locator(out, source);
  out.value = locator.convert(document, "", 0);
  return out;
}

std::string key_path(const std::string& pointer) {
  std::string out;
  std::size_t at = 0;
  while (at < pointer.size()) {
    const auto next = pointer.find('/', at + 1);
    std::string token =
        pointer.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    for (std::size_t i = 0; (i = token.find("~1", i)) != std::string::npos;)
      token.replace(i, 2, "/");
    for (std::size_t i = 0; (i = token.find("~0", i)) != std::string::npos;)
      token.replace(i, 2, "~");
    const bool index =
        !token.empty() &&
        std::all_of(token.begin(), token.end(), [](unsigned char c) { return std::isdigit(c); });
    // Appended piece by piece: GCC 12 warns, wrongly, on "literal" + std::string&& (-Wrestrict).
    if (index) {
      out += '[';
      out += token;
      out += ']';
    } else {
      if (!out.empty()) out += '.';
      out += token;
    }
    at = next == std::string::npos ? pointer.size() : next;
  }
  return out;
}

}  // namespace slamtune
