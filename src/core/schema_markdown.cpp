#include "core/schema_markdown.hpp"

#include <fmt/format.h>

#include <set>
#include <vector>

#include "core/yaml_schema.hpp"

namespace slamtune {
namespace {

using Json = nlohmann::json;

// A definition that is a mapping of keys gets its own section; its references link there.
bool has_section(const Json& s) {
  return s.is_object() && (s.contains("properties") || s.contains("allOf"));
}

std::string anchor(const std::string& name) {
  return name;
}

std::string cell(std::string text) {
  for (std::size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2)
    text.replace(i, 1, "\\|");
  for (std::size_t i = 0; (i = text.find('\n', i)) != std::string::npos;) text.replace(i, 1, " ");
  return text;
}

std::string value_text(const Json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

class Page {
 public:
  explicit Page(const Json& schema) : schema_(schema) {}

  // What the key's value is: a link to a section, or the expectation in words.
  std::string kind_of(const Json& s) const {
    if (s.is_boolean()) return "any value";
    if (s.contains("$ref")) {
      const auto ref = s["$ref"].get<std::string>();
      const auto name = ref.substr(ref.rfind('/') + 1);
      const Json* target = definition(name);
      if (target && has_section(*target)) return fmt::format("[{}](#{})", name, anchor(name));
    }
    for (const char* any : {"anyOf", "oneOf"}) {
      if (!s.contains(any)) continue;
      std::vector<std::string> parts;
      for (const auto& b : s[any]) parts.push_back(kind_of(b));
      std::string out;
      for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? " or " : "") + parts[i];
      return out;
    }
    if (s.contains("additionalProperties") && s["additionalProperties"].is_object() &&
        !s.contains("properties"))
      return "a mapping of names to " + kind_of(s["additionalProperties"]);
    return schema_expectation(s, schema_);
  }

  std::string section(const std::string& name, const Json& s, int level) const {
    std::string out = fmt::format("{} {}\n\n", std::string(level, '#'), name);
    if (s.contains("description")) out += s["description"].get<std::string>() + "\n\n";
    std::vector<std::pair<std::string, const Json*>> keys;
    collect(s, keys);
    if (s.contains("allOf")) out += kinds_note(s);
    if (!keys.empty()) {
      std::set<std::string> required;
      if (s.contains("required"))
        for (const auto& r : s["required"]) required.insert(r.get<std::string>());
      out += "| key | value | default | description |\n|---|---|---|---|\n";
      std::set<std::string> seen;
      for (const auto& [key, sub] : keys) {
        if (!seen.insert(key).second) continue;
        const Json& shown = resolved(*sub);
        const std::string def = sub->contains("default")    ? value_text((*sub)["default"])
                                : shown.contains("default") ? value_text(shown["default"])
                                : required.contains(key)    ? "required"
                                                            : "";
        // A key's own description, else that of the definition it refers to, unless that
        // definition has a section of its own (which then describes it).
        std::string description;
        if (sub->contains("description"))
          description = (*sub)["description"].get<std::string>();
        else if (shown.contains("description") && !has_section(shown))
          description = shown["description"].get<std::string>();
        if (shown.contains("x-hint") && description.empty())
          description = shown["x-hint"].get<std::string>();
        out += fmt::format("| `{}` | {} | {} | {} |\n", key, cell(kind_of(*sub)), cell(def),
                           cell(description));
      }
      out += "\n";
    }
    if (s.contains("examples")) {
      out += "Example:\n\n```yaml\n";
      for (const auto& e : s["examples"]) out += yaml_of(e, 0) + "\n";
      out += "```\n\n";
    }
    return out;
  }

  const Json* definition(const std::string& name) const {
    if (!schema_.contains("definitions") || !schema_["definitions"].contains(name)) return nullptr;
    return &schema_["definitions"][name];
  }

 private:
  const Json& resolved(const Json& s) const {
    if (!s.is_object() || !s.contains("$ref")) return s;
    const auto ref = s["$ref"].get<std::string>();
    const Json* d = definition(ref.substr(ref.rfind('/') + 1));
    return d ? *d : s;
  }

  // The keys of a mapping, those of every if/then branch included (the table says which kind).
  void collect(const Json& s, std::vector<std::pair<std::string, const Json*>>& keys) const {
    if (s.contains("properties"))
      for (const auto& [key, sub] : s["properties"].items())
        if (!sub.is_boolean()) keys.emplace_back(key, &sub);
    if (s.contains("allOf"))
      for (const auto& branch : s["allOf"])
        if (branch.contains("then")) collect(branch["then"], keys);
  }

  // "kind: ga allows population, generations, ..." for schemas whose keys depend on a kind.
  std::string kinds_note(const Json& s) const {
    std::string out;
    for (const auto& branch : s["allOf"]) {
      if (!branch.contains("if") || !branch.contains("then")) continue;
      for (const auto& [key, condition] : branch["if"]["properties"].items()) {
        std::vector<std::string> names;
        if (branch["then"].contains("properties"))
          for (const auto& [k, _] : branch["then"]["properties"].items())
            if (k != key) names.push_back("`" + k + "`");
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        out += fmt::format("- `{}: {}` takes {}\n", key, value_text(condition["const"]),
                           list.empty() ? "no other key" : list);
      }
    }
    return out.empty() ? out : out + "\n";
  }

  static std::string yaml_of(const Json& v, int indent) {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    if (v.is_object()) {
      std::string out;
      for (const auto& [k, x] : v.items()) {
        const bool nested = (x.is_object() || x.is_array()) && !x.empty();
        out += (out.empty() ? "" : "\n") + pad + k + ":" +
               (nested ? "\n" + yaml_of(x, indent + 2) : " " + yaml_of(x, 0));
      }
      return out;
    }
    if (v.is_array()) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : "\n") + pad + "- " + yaml_of(x, 0);
      return v.empty() ? "[]" : out;
    }
    return value_text(v);
  }

  const Json& schema_;
};

}  // namespace

std::string schema_markdown(const Json& schema, const std::string& title,
                            const std::string& intro) {
  const Page page(schema);
  std::string out = fmt::format(
      "# {}\n\n<!-- Generated by `slamtune schema ... --markdown` from the schema: edit the "
      "schema, not this page. -->\n\n{}\n\n",
      title, intro);
  out += page.section("The file", schema, 2);
  if (schema.contains("definitions")) {
    for (const auto& [name, s] : schema["definitions"].items()) {
      if (has_section(s)) out += page.section(name, s, 2);
    }
  }
  return out;
}

}  // namespace slamtune
