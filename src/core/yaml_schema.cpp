#include "core/yaml_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "core/input_error.hpp"

namespace slamtune {

struct YamlSchema::Compiled {
  valijson::Schema schema;
};

namespace {

using Json = nlohmann::json;

std::string escape(const std::string& key) {
  std::string out;
  for (const char c : key) out += c == '~' ? "~0" : (c == '/' ? "~1" : std::string(1, c));
  return out;
}

std::string unescape(std::string token) {
  for (std::size_t i = 0; (i = token.find("~1", i)) != std::string::npos;) token.replace(i, 2, "/");
  for (std::size_t i = 0; (i = token.find("~0", i)) != std::string::npos;) token.replace(i, 2, "~");
  return token;
}

std::vector<std::string> tokens(const std::string& pointer) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < pointer.size()) {
    const auto next = pointer.find('/', at + 1);
    out.push_back(unescape(
        pointer.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1)));
    at = next == std::string::npos ? pointer.size() : next;
  }
  return out;
}

// valijson's context ("<root>", "[steps]", "[0]") as a JSON pointer into `document`.
std::string pointer_of(const std::vector<std::string>& context, const Json& document) {
  std::string pointer;
  const Json* at = &document;
  for (const auto& part : context) {
    if (part.size() < 2 || part.front() != '[' || part.back() != ']') continue;  // "<root>"
    const std::string key = part.substr(1, part.size() - 2);
    pointer += "/" + escape(key);
    if (at && at->is_object() && at->contains(key)) {
      at = &(*at)[key];
    } else if (at && at->is_array()) {
      const auto i = static_cast<std::size_t>(std::strtoull(key.c_str(), nullptr, 10));
      at = i < at->size() ? &(*at)[i] : nullptr;
    } else {
      at = nullptr;
    }
  }
  return pointer;
}

const Json* value_at(const Json& document, const std::string& pointer) {
  const Json* at = &document;
  for (const auto& token : tokens(pointer)) {
    if (at->is_object() && at->contains(token)) {
      at = &(*at)[token];
    } else if (at->is_array() && !token.empty() &&
               std::all_of(token.begin(), token.end(),
                           [](unsigned char c) { return std::isdigit(c); }) &&
               std::stoull(token) < at->size()) {
      at = &(*at)[std::stoull(token)];
    } else {
      return nullptr;
    }
  }
  return at;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string number_text(const Json& n) {
  return n.is_number_integer() ? std::to_string(n.get<std::int64_t>())
                               : fmt::format("{:g}", n.get<double>());
}

std::string shown(const Json* value) {
  if (!value) return "nothing";
  if (value->is_null()) return "nothing (an empty value)";
  if (value->is_string()) return "'" + value->get<std::string>() + "'";
  if (value->is_object()) return value->empty() ? "an empty mapping" : "a mapping";
  if (value->is_array()) return value->empty() ? "an empty list" : "a list";
  return value->dump();
}

// What a value that `schema` describes must be, in words.
std::string expectation(const Json& schema, const Json& root);

const Json& resolve_ref(const Json& schema, const Json& root) {
  const Json* at = &schema;
  for (int guard = 0; guard < 16 && at->is_object() && at->contains("$ref"); ++guard) {
    const auto ref = (*at)["$ref"].get<std::string>();
    if (ref.rfind("#", 0) != 0) break;
    const Json* target = value_at(root, ref.substr(1));
    if (!target) break;
    at = target;
  }
  return *at;
}

std::string type_words(const std::string& type) {
  if (type == "integer") return "a whole number";
  if (type == "number") return "a number";
  if (type == "boolean") return "true or false";
  if (type == "string") return "a text value";
  if (type == "array") return "a list";
  if (type == "object") return "a mapping (key: value)";
  if (type == "null") return "empty";
  return type;
}

std::string range_words(const Json& s) {
  std::vector<std::string> parts;
  if (s.contains("minimum") && s.contains("maximum"))
    return fmt::format(" from {} to {}", number_text(s["minimum"]), number_text(s["maximum"]));
  if (s.contains("exclusiveMinimum") && s.contains("exclusiveMaximum"))
    return fmt::format(" strictly between {} and {}", number_text(s["exclusiveMinimum"]),
                       number_text(s["exclusiveMaximum"]));
  if (s.contains("minimum")) parts.push_back(">= " + number_text(s["minimum"]));
  if (s.contains("exclusiveMinimum")) parts.push_back("> " + number_text(s["exclusiveMinimum"]));
  if (s.contains("maximum")) parts.push_back("<= " + number_text(s["maximum"]));
  if (s.contains("exclusiveMaximum")) parts.push_back("< " + number_text(s["exclusiveMaximum"]));
  if (s.contains("multipleOf")) parts.push_back("a multiple of " + number_text(s["multipleOf"]));
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? " " : " and ") + p;
  return out;
}

std::string expectation(const Json& raw, const Json& root) {
  const Json& s = resolve_ref(raw, root);
  if (!s.is_object()) return "a valid value";
  if (s.contains("x-expect")) return s["x-expect"].get<std::string>();
  if (s.contains("const"))
    return s["const"].is_string() ? "'" + s["const"].get<std::string>() + "'" : s["const"].dump();
  if (s.contains("enum")) {
    std::vector<std::string> names;
    for (const auto& e : s["enum"])
      names.push_back(e.is_string() ? e.get<std::string>() : e.dump());
    return "one of " + quoted_list(names);
  }
  for (const char* any : {"anyOf", "oneOf"}) {
    if (s.contains(any)) {
      std::vector<std::string> words;
      for (const auto& branch : s[any]) words.push_back(expectation(branch, root));
      std::string out;
      for (std::size_t i = 0; i < words.size(); ++i)
        out += (i == 0 ? "" : (i + 1 == words.size() ? " or " : ", ")) + words[i];
      return out;
    }
  }
  std::string out;
  if (s.contains("type")) {
    if (s["type"].is_array()) {
      std::vector<std::string> words;
      for (const auto& t : s["type"]) words.push_back(type_words(t.get<std::string>()));
      out = quoted_list(words);
      const auto last = out.rfind(", ");
      if (last != std::string::npos) out.replace(last, 2, " or ");
    } else {
      const auto type = s["type"].get<std::string>();
      out = type_words(type);
      const bool non_empty =
          type == "array" && s.contains("minItems") && s["minItems"].get<int>() > 0;
      if (non_empty) out = "a non-empty list";
      if (type == "array" && s.contains("items")) out += ", each " + expectation(s["items"], root);
      if (type == "object" && s.contains("minProperties") && s["minProperties"].get<int>() > 0)
        out = "a non-empty mapping (key: value)";
      if (type == "string" && s.contains("minLength") && s["minLength"].get<int>() > 0)
        out = "a non-empty text value";
    }
  }
  out += range_words(s);
  return out.empty() ? "a valid value" : out;
}

// The properties an object schema allows, for "did you mean" and "allowed:".
void allowed_keys(const Json& raw, const Json& root, const Json* instance,
                  std::set<std::string>& out);

// The branches of `allOf` whose `if` holds for `instance` (only `if`s of {properties: {K:
// {const: V}}}, as slamtune's schemas write them: a `kind:` that picks the keys).
std::vector<const Json*> applying_branches(const Json& s, const Json* instance) {
  std::vector<const Json*> out;
  if (!s.contains("allOf")) return out;
  for (const auto& branch : s["allOf"]) {
    if (!branch.contains("if")) {
      out.push_back(&branch);
      continue;
    }
    bool holds = instance && instance->is_object();
    if (holds && branch["if"].contains("properties")) {
      for (const auto& [key, condition] : branch["if"]["properties"].items()) {
        if (!condition.contains("const")) continue;
        holds = holds && instance->contains(key) && (*instance)[key] == condition["const"];
      }
    }
    if (holds && branch.contains("then")) out.push_back(&branch["then"]);
    if (!holds && branch.contains("else")) out.push_back(&branch["else"]);
  }
  return out;
}

void allowed_keys(const Json& raw, const Json& root, const Json* instance,
                  std::set<std::string>& out) {
  const Json& s = resolve_ref(raw, root);
  if (!s.is_object()) return;
  if (s.contains("properties"))
    for (const auto& [key, _] : s["properties"].items()) out.insert(key);
  for (const auto* branch : applying_branches(s, instance))
    allowed_keys(*branch, root, instance, out);
  for (const char* any : {"anyOf", "oneOf"})
    if (s.contains(any))
      for (const auto& b : s[any]) allowed_keys(b, root, instance, out);
}

// The subschema of `key` within object schema `s` (branches and anyOf searched too).
const Json* child_schema(const Json& raw, const Json& root, const Json* instance,
                         const std::string& key) {
  const Json& s = resolve_ref(raw, root);
  if (!s.is_object()) return nullptr;
  if (instance && instance->is_array() && s.contains("items")) return &s["items"];
  if (s.contains("properties") && s["properties"].contains(key)) return &s["properties"][key];
  for (const auto* branch : applying_branches(s, instance))
    if (const auto* found = child_schema(*branch, root, instance, key)) return found;
  for (const char* any : {"anyOf", "oneOf"}) {
    if (!s.contains(any)) continue;
    for (const auto& b : s[any]) {
      const Json& bs = resolve_ref(b, root);
      // Only the branch of the instance's kind: a list's items for a list, a mapping's keys.
      const bool fits = !bs.contains("type") || !instance ||
                        (instance->is_array() && bs["type"] == "array") ||
                        (instance->is_object() && bs["type"] == "object");
      if (fits)
        if (const auto* found = child_schema(b, root, instance, key)) return found;
    }
  }
  if (s.contains("additionalProperties") && s["additionalProperties"].is_object())
    return &s["additionalProperties"];
  return nullptr;
}

std::string quote_after(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) return "";
  const auto begin = at + marker.size();
  const auto end = text.find('\'', begin);
  return end == std::string::npos ? "" : text.substr(begin, end - begin);
}

std::string with_hint(const Json* schema, const Json& root, std::string message) {
  if (!schema) return message;
  const Json& s = resolve_ref(*schema, root);
  if (s.is_object() && s.contains("x-hint")) message += ": " + s["x-hint"].get<std::string>();
  return message;
}

// Edits from one word to the other, a swap of two neighbouring letters counting one (the
// optimal-string-alignment distance): typos are mostly one letter wrong, missing, extra or swapped.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

}  // namespace

std::string schema_expectation(const Json& subschema, const Json& root) {
  return expectation(subschema, root);
}

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const auto d = edit_distance(word, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

YamlSchema::YamlSchema(Json schema)
    : schema_(std::move(schema)), compiled_(std::make_unique<Compiled>()) {
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  valijson::adapters::NlohmannJsonAdapter adapter(schema_);
  try {
    parser.populateSchema(adapter, compiled_->schema);
  } catch (const std::exception& e) {
    throw std::logic_error(std::string("a built-in schema does not compile: ") + e.what());
  }
}

YamlSchema::~YamlSchema() = default;
YamlSchema::YamlSchema(YamlSchema&&) noexcept = default;

const Json* YamlSchema::describe(const Json& document, const std::string& pointer) const {
  const Json* schema = &schema_;
  const Json* instance = &document;
  for (const auto& token : tokens(pointer)) {
    schema = child_schema(*schema, schema_, instance, token);
    if (!schema) return nullptr;
    instance = instance ? value_at(*instance, "/" + escape(token)) : nullptr;
  }
  return &resolve_ref(*schema, schema_);
}

std::vector<SchemaProblem> YamlSchema::problems(const LocatedYaml& document) const {
  // Weak types: a quoted "3" is also a number, as slamtune always read one. (valijson's weak
  // types do not make a plain 10 text: schemas list the number types where a word may be one.)
  valijson::Validator validator(valijson::Validator::kWeakTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(document.value);
  if (validator.validate(compiled_->schema, target, &results)) return {};

  struct Found {
    std::string pointer;  // where the problem is (an unknown or missing key: its own pointer)
    SourcePosition at;
    std::string message;
  };
  std::vector<Found> found;
  valijson::ValidationResults::Error error;
  while (results.popError(error)) {
    const auto& text = error.description;
    // Wrappers repeat a problem one level up ("Failed to validate item #0 in array.").
    if (text.rfind("Failed to validate", 0) == 0 || text.rfind("Cannot validate", 0) == 0) continue;
    const std::string pointer = pointer_of(error.context, document.value);
    const std::string path = key_path(pointer);
    const std::string where = path.empty() ? "the file" : path;
    const Json* instance = value_at(document.value, pointer);
    const Json* schema = describe(document.value, pointer);
    if (const auto key = quote_after(text, "additionalProperties' constraints: '"); !key.empty()) {
      std::set<std::string> allowed;
      if (schema) allowed_keys(*schema, schema_, instance, allowed);
      const std::vector<std::string> names(allowed.begin(), allowed.end());
      const auto guess = closest_name(key, names);
      // A schema may call its keys something else ("x-key-kind": "step": unknown step 'x').
      const Json* object = schema ? &resolve_ref(*schema, schema_) : nullptr;
      const std::string kind = object && object->is_object() && object->contains("x-key-kind")
                                   ? (*object)["x-key-kind"].get<std::string>()
                                   : "key";
      found.push_back({pointer + "/" + escape(key), document.key_at(pointer + "/" + escape(key)),
                       fmt::format("unknown {} '{}' in {}{} (allowed: {})", kind, key, where,
                                   guess.empty() ? "" : "; did you mean '" + guess + "'?",
                                   quoted_list(names))});
    } else if (const auto missing = quote_after(text, "Missing required property '");
               !missing.empty()) {
      const Json* child = schema ? child_schema(*schema, schema_, instance, missing) : nullptr;
      std::string expected = child ? expectation(*child, schema_) : "";
      found.push_back({pointer + "/" + escape(missing), document.value_at(pointer),
                       with_hint(child, schema_,
                                 fmt::format("{} needs '{}'{}", where, missing,
                                             expected.empty() || expected == "a valid value"
                                                 ? ""
                                                 : " (" + expected + ")"))});
    } else {
      found.push_back(
          {pointer, document.value_at(pointer),
           with_hint(schema, schema_,
                     fmt::format("{}: must be {} (got {})", where,
                                 schema ? expectation(*schema, schema_) : "a valid value",
                                 shown(instance)))});
    }
  }
  // A problem inside a value says more than one about the value as a whole (a list whose third
  // name is a number fails both as a name and as a list): keep the innermost, one per place.
  std::vector<SchemaProblem> out;
  std::set<std::string> said;
  std::stable_sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  for (const auto& f : found) {
    const bool outer = std::any_of(found.begin(), found.end(), [&](const Found& g) {
      return g.pointer.size() > f.pointer.size() && g.pointer.rfind(f.pointer + "/", 0) == 0;
    });
    if (outer || !said.insert(f.pointer).second) continue;
    out.push_back({f.at, key_path(f.pointer), f.message});
  }
  return out;
}

void YamlSchema::check(const LocatedYaml& document, const std::string& source) const {
  const auto found = problems(document);
  if (found.empty()) return;
  throw InputError(source, found.front().at.line, found.front().at.column, found.front().message);
}

}  // namespace slamtune
