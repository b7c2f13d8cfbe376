#pragma once
// A JSON Schema (draft 7) that checks YAML files, compiled once. Validation is valijson's (with
// its nlohmann-json adapter over core/located_yaml's typed copy of the document: Debian's
// valijson 1.0 yaml-cpp adapter does not compile with its own validator, its array iterator
// lacks the decrement uniqueItems uses). What valijson finds is worded here, for people:
//   FILE:LINE:COLUMN: steps[1].train.budget.runs: must be a whole number >= 1 (got 0)
// naming the key path and, from the schema, what the value must be; an unknown key gets
// "did you mean" the nearest allowed key. Schemas may give a key `x-hint` (a sentence said after
// any problem with it), `x-expect` (what the value must be, in words) and a mapping `x-key-kind`
// (what its keys are called: "unknown step" rather than "unknown key").

#include <yaml-cpp/yaml.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/located_yaml.hpp"

namespace slamtune {

struct SchemaProblem {
  SourcePosition at;
  std::string path;     // key path, "" for the document
  std::string message;  // what is wrong and what to change, without the location
};

class YamlSchema {
 public:
  // Throws std::logic_error when `schema` is not a schema valijson can compile (a bug here).
  explicit YamlSchema(nlohmann::json schema);
  ~YamlSchema();
  YamlSchema(YamlSchema&&) noexcept;

  const nlohmann::json& json() const { return schema_; }

  // Every problem, in the order of the file.
  std::vector<SchemaProblem> problems(const LocatedYaml& document) const;
  // Throws InputError (source:line:column: path: message) at the file's first problem.
  void check(const LocatedYaml& document, const std::string& source) const;

  // The subschema that describes `pointer` in `document` ($ref and if/then applied), or null.
  const nlohmann::json* describe(const nlohmann::json& document, const std::string& pointer) const;

 private:
  struct Compiled;
  nlohmann::json schema_;
  std::unique_ptr<Compiled> compiled_;
};

// What a value that `subschema` describes must be, in words ("a whole number >= 1", "one of t,
// z"), its references resolved in `root`: the messages' and the reference pages' wording.
std::string schema_expectation(const nlohmann::json& subschema, const nlohmann::json& root);

// The closest of `candidates` to `word` by edit distance, when it is close enough to be a typo
// (at most a third of the word's length, at least 1); "" when none is.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace slamtune
