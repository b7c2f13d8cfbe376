#include "studyfile/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "core/input_lines.hpp"
#include "core/located_yaml.hpp"
#include "core/parse_number.hpp"
#include "studyfile/race_sequences.hpp"
#include "studyfile/step_order_checks.hpp"
#include "studyfile/study_file_schema.hpp"

namespace slamtune::studyfile {

std::string step_kind(const StepSpec& step) {
  static const char* kKinds[] = {"baseline", "sensitivity", "train",   "select",
                                 "test",     "validate",    "ablation"};
  return kKinds[step.index()];
}

std::string step_name(const StepSpec& step) {
  if (const auto* t = std::get_if<TrainStep>(&step)) return t->name;
  if (const auto* t = std::get_if<TestStep>(&step)) return t->name;
  if (const auto* v = std::get_if<ValidateStep>(&step)) return v->name;
  if (const auto* a = std::get_if<AblationStep>(&step)) return a->name;
  return step_kind(step);
}

std::vector<std::size_t> ValidateStep::looks() const {
  std::vector<std::size_t> out;
  for (std::size_t n = min_repeats; n < max_repeats; n += std::max<std::size_t>(repeats_step, 1))
    out.push_back(n);
  out.push_back(max_repeats);
  return out;
}

const SequenceEntry* StudyFile::find_sequence(const std::string& sequence) const {
  for (const auto& s : sequences) {
    if (s.name == sequence) return &s;
  }
  return nullptr;
}

namespace {

// Reading a schema-checked study file (studyfile/study_file_schema.hpp): types, ranges and keys
// are known to be right, so what is left is building the typed study and the checks only the
// study can make (sequences that are defined, durations, a race that can succeed).
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }
  std::size_t line(const YAML::Node& node) const {
    return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 0;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(source_, line(node), message);
  }
  std::size_t count(const YAML::Node& node) const { return node.as<std::size_t>(); }
  double number(const YAML::Node& node) const { return node.as<double>(); }
  bool flag(const YAML::Node& node) const { return node.as<bool>(); }
  std::string text(const YAML::Node& node) const { return node.as<std::string>(); }
  // A parameter value as written: a whole number, a finite number, true/false, or text.
  ParamValue value(const YAML::Node& node) const {
    const std::string word = node.as<std::string>();
    if (const auto i = parse_int64(word)) return *i;
    if (const auto d = parse_finite_double(word)) return *d;
    if (word == "true" || word == "false") return word == "true";
    return word;
  }
  std::vector<std::string> names(const YAML::Node& node) const {
    std::vector<std::string> out;
    if (node.IsScalar()) {
      out.push_back(node.as<std::string>());
    } else {
      for (const auto& item : node) out.push_back(item.as<std::string>());
    }
    return out;
  }
  IntervalKind interval(const YAML::Node& node) const { return *parse_interval_kind(text(node)); }
  // "90s", "15m", "2h", "500ms" or a bare number of seconds.
  double seconds(const YAML::Node& node, const std::string& key) const {
    const std::string t = text(node);
    std::size_t digits = 0;
    while (digits < t.size() &&
           (std::isdigit(static_cast<unsigned char>(t[digits])) || t[digits] == '.')) {
      ++digits;
    }
    const auto number = parse_finite_double(t.substr(0, digits));
    const std::string unit = t.substr(digits);
    double scale = 0.0;
    if (unit.empty() || unit == "s") scale = 1.0;
    if (unit == "ms") scale = 1e-3;
    if (unit == "m" || unit == "min") scale = 60.0;
    if (unit == "h") scale = 3600.0;
    if (!number || scale == 0.0) {
      fail(node, fmt::format("'{}': '{}' is not a duration (write 90s, 15m, 2h)", key, t));
    }
    if (*number <= 0.0) fail(node, fmt::format("'{}' must be positive", key));
    return *number * scale;
  }

 private:
  std::string source_;
};

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}

// What a step reads with: the reader, and the study so far (its sequences).
struct StepContext {
  const Reader& r;
  const StudyFile& study;

  // Each named sequence must be defined under sequences:, and named once.
  std::vector<std::string> sequences(const YAML::Node& node, const std::string& key) const {
    const auto names = r.names(node);
    std::set<std::string> seen;
    for (const auto& n : names) {
      if (!study.find_sequence(n)) {
        r.fail(node, fmt::format("'{}': sequence '{}' is not defined under sequences:", key, n));
      }
      if (!seen.insert(n).second) r.fail(node, fmt::format("'{}': sequence '{}' twice", key, n));
    }
    return names;
  }
};

void read_header(const Reader& r, const YAML::Node& root, const std::filesystem::path& base,
                 StudyFile& study) {
  study.name = r.text(root["study"]);
  if (root["storage"]) {
    study.storage = r.text(root["storage"]);
    const std::string prefix = "sqlite:";
    if (study.storage.rfind(prefix, 0) == 0 && study.storage != "sqlite::memory:") {
      study.storage = prefix + resolve(base, study.storage.substr(prefix.size())).string();
    }
  } else {
    study.storage = "sqlite:" + (base / (study.name + ".db")).string();
  }
  if (root["seed"]) study.seed = root["seed"].as<std::uint64_t>();
  if (root["workers"]) study.workers = r.count(root["workers"]);
}

// target: inline mapping, or the path of a target file (read here, checked by the target
// layer when the study is set up).
void read_target(const Reader& r, const YAML::Node& target, const std::filesystem::path& base,
                 StudyFile& study) {
  if (!target.IsScalar()) {
    study.target = target;
    study.target_base_dir = base;
    study.target_source = r.source();
    return;
  }
  const auto file = resolve(base, target.as<std::string>());
  std::ifstream in(file);
  if (!in) r.fail(target, fmt::format("cannot open target file {}", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  try {
    study.target = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  study.target_base_dir = file.parent_path();
  study.target_source = file.string();
}

// The keys of an ASL sequence (schema-checked: alpha in [0, 1], max_diff > 0, numbers finite).
void read_asl_keys(const Reader& r, const YAML::Node& value, SequenceEntry& seq) {
  if (const auto alpha = value["rectify_alpha"]) {
    seq.rectify_alpha = r.number(alpha);
    seq.rectify_alpha_line = r.line(alpha);
  }
  if (const auto truth = value["ground_truth"]) {
    if (truth["offset"]) seq.ground_truth_offset = r.number(truth["offset"]);
    if (truth["max_diff"]) seq.ground_truth_max_diff = r.number(truth["max_diff"]);
    seq.ground_truth_line = r.line(truth);
  }
}

void read_sequences(const Reader& r, const YAML::Node& sequences, const std::filesystem::path& base,
                    StudyFile& study) {
  for (const auto& entry : sequences) {
    SequenceEntry seq;
    seq.name = entry.first.as<std::string>();
    seq.line = r.line(entry.first);
    const auto& value = entry.second;
    if (value.IsScalar()) {
      seq.path = resolve(base, value.as<std::string>());
    } else {
      seq.path = resolve(base, r.text(value["path"]));
      if (value["frames"]) seq.frames = r.text(value["frames"]);
      read_asl_keys(r, value, seq);
    }
    study.sequences.push_back(seq);
  }
}

// Baseline and test steps both run configs M times on a set of sequences with a CI.
template <typename Step>
void read_repeated_runs(const StepContext& c, const YAML::Node& body, Step& s) {
  s.sequences = c.sequences(body["sequences"], "sequences");
  if (body["repeats"]) s.repeats = c.r.count(body["repeats"]);
  if (body["interval"]) s.interval = c.r.interval(body["interval"]);
  if (body["level"]) s.level = c.r.number(body["level"]);
}

StepSpec read_baseline(const StepContext& c, const YAML::Node& body, const YAML::Node&) {
  BaselineStep s;
  read_repeated_runs(c, body, s);
  return s;
}

StepSpec read_sensitivity(const StepContext& c, const YAML::Node& body, const YAML::Node&) {
  const Reader& r = c.r;
  SensitivityStep s;
  s.sequence = c.sequences(body["sequence"], "sequence").front();
  if (body["repeats"]) s.repeats = r.count(body["repeats"]);
  if (body["parameters"]) s.parameters = r.names(body["parameters"]);
  if (body["placebo"]) s.placebo = r.text(body["placebo"]);
  if (body["top"]) s.top = r.count(body["top"]);
  if (body["alpha"]) s.alpha = r.number(body["alpha"]);
  if (body["resamples"]) s.resamples = r.count(body["resamples"]);
  if (body["rank_by"]) s.rank_by_failure_aware = r.text(body["rank_by"]) == "failure_aware";
  if (body["drop_failing_values"]) s.drop_failing_values = r.flag(body["drop_failing_values"]);
  return s;
}

StepSpec read_train(const StepContext& c, const YAML::Node& body, const YAML::Node& at) {
  const Reader& r = c.r;
  TrainStep s;
  s.line = r.line(at);
  if (body["name"]) s.name = r.text(body["name"]);
  s.sequences = c.sequences(body["sequences"], "sequences");
  s.optimizer = body["optimizer"];
  const auto budget = body["budget"];
  if (budget["runs"]) s.budget.runs = r.count(budget["runs"]);
  if (budget["time"]) s.budget.seconds = r.seconds(budget["time"], "budget.time");
  if (body["repeats"]) s.repeats = r.count(body["repeats"]);
  if (const auto p = body["parameters"]) {
    const bool word = p.IsScalar() && (p.Scalar() == "sensitivity" || p.Scalar() == "space");
    s.parameters_from_sensitivity = word && p.Scalar() == "sensitivity";
    if (!word) s.parameters = r.names(p);
  }
  return s;
}

StepSpec read_select(const StepContext& c, const YAML::Node& body, const YAML::Node&) {
  SelectStep s;
  if (body["top"]) s.top = c.r.count(body["top"]);
  if (body["from"]) s.from = c.r.names(body["from"]);
  if (body["fallback"] && c.r.text(body["fallback"]) == "best") s.fallback = SelectFallback::best;
  if (body["require_eq_4_1"]) {
    if (c.study.objective_count() < 2) {
      c.r.fail(body["require_eq_4_1"],
               "select's 'require_eq_4_1' chooses for a study of several objectives; with one, "
               "eq. 4.1 always applies: leave the key out");
    }
    s.require_eq_4_1 = c.r.flag(body["require_eq_4_1"]);
  }
  return s;
}

StepSpec read_test(const StepContext& c, const YAML::Node& body, const YAML::Node&) {
  TestStep s;
  if (body["name"]) s.name = c.r.text(body["name"]);
  read_repeated_runs(c, body, s);
  return s;
}

// The sequence is the unit of evidence (method/validation_race.hpp): m validation sequences
// give a smallest p-value of 2^-m, however many seeds each runs, and below the threshold a
// survivor must meet, the race could only ever say "keep the default".
void require_race_can_succeed(const Reader& r, const YAML::Node& at, const ValidateStep& s) {
  const std::size_t m = s.sequences.size();
  const std::size_t needed = race_sequences_needed(s.candidates, s.looks().size(), s.alpha);
  if (m >= needed) return;
  const double threshold =
      s.alpha / static_cast<double>(s.candidates) / static_cast<double>(s.looks().size());
  r.fail(at, fmt::format(
                 "a race on {} validation sequence{} cannot succeed: the sequence is the unit of "
                 "evidence (seeds only reduce each sequence's noise), and {} sequences give a "
                 "smallest possible p-value of 2^-{} = {:.3g}, not below the {:.3g} a survivor "
                 "must reach (alpha {} / {} candidates / {} looks); this race needs at least {} "
                 "validation sequences: add sequences the tuning never saw, or race fewer "
                 "candidates or looks",
                 m, m == 1 ? "" : "s", m, m, std::ldexp(1.0, -static_cast<int>(m)), threshold,
                 s.alpha, s.candidates, s.looks().size(), needed));
}

StepSpec read_validate(const StepContext& c, const YAML::Node& body, const YAML::Node& at) {
  const Reader& r = c.r;
  ValidateStep s;
  s.line = r.line(at);
  if (body["name"]) s.name = r.text(body["name"]);
  s.sequences = c.sequences(body["sequences"], "sequences");
  if (body["candidates"]) s.candidates = r.count(body["candidates"]);
  if (const auto repeats = body["repeats"]) {
    if (repeats.IsScalar()) {
      s.min_repeats = s.max_repeats = r.count(repeats);
    } else {
      if (repeats["min"]) s.min_repeats = r.count(repeats["min"]);
      if (repeats["max"]) s.max_repeats = r.count(repeats["max"]);
      if (repeats["step"]) s.repeats_step = r.count(repeats["step"]);
      if (s.min_repeats > s.max_repeats) {
        r.fail(repeats,
               fmt::format("repeats: min {} is above max {}", s.min_repeats, s.max_repeats));
      }
    }
  }
  if (body["alpha"]) s.alpha = r.number(body["alpha"]);
  if (body["require_eq_4_1"]) s.require_eq_4_1 = r.flag(body["require_eq_4_1"]);
  // A margin and a preference only mean something where accuracy is traded for another
  // objective (issue 34).
  for (const char* key : {"margin", "prefer"}) {
    if (body[key] && c.study.objective_count() < 2) {
      r.fail(body[key], fmt::format("'{}' needs several 'objectives' (e.g. ate_rmse and "
                                    "cpu_seconds_per_frame) at the top of the study file",
                                    key));
    }
  }
  if (body["margin"]) s.margin = read_margin(body["margin"], r.source());
  if (body["prefer"]) s.prefer = read_prefer(body["prefer"], r.source(), *c.study.objectives);
  require_race_can_succeed(r, at, s);
  return s;
}

StepSpec read_ablation(const StepContext& c, const YAML::Node& body, const YAML::Node& at) {
  const Reader& r = c.r;
  AblationStep s;
  s.line = r.line(at);
  if (body["name"]) s.name = r.text(body["name"]);
  if (body["sequences"]) s.sequences = c.sequences(body["sequences"], "sequences");
  if (body["repeats"]) s.repeats = r.count(body["repeats"]);
  if (body["alpha"]) s.alpha = r.number(body["alpha"]);
  if (body["racing"]) s.racing = r.flag(body["racing"]);
  if (const auto to = body["to"]; to && to.IsMap()) {
    s.to_recommended = false;
    for (const auto& entry : to) s.to[entry.first.as<std::string>()] = r.value(entry.second);
  }
  if (!s.sequences.empty() && s.sequences.size() * s.repeats < 2) {
    r.fail(at, "an ablation needs at least 2 sequences x seeds to pair each change");
  }
  return s;
}

using StepReader = StepSpec (*)(const StepContext&, const YAML::Node&, const YAML::Node&);

// The schema allows exactly these kinds.
StepReader reader_of(const std::string& kind) {
  static const std::map<std::string, StepReader> kReaders = {
      {"baseline", read_baseline}, {"sensitivity", read_sensitivity},
      {"train", read_train},       {"select", read_select},
      {"test", read_test},         {"validate", read_validate},
      {"ablation", read_ablation}};
  return kReaders.at(kind);
}

void read_steps(const Reader& r, const YAML::Node& steps, StudyFile& study) {
  const StepContext context{r, study};
  std::set<std::string> step_names;
  for (const auto& item : steps) {
    const auto kind = item.begin()->first.as<std::string>();
    const bool empty = item.begin()->second.IsNull();
    const YAML::Node body = empty ? YAML::Node(YAML::NodeType::Map) : item.begin()->second;
    const YAML::Node at = empty ? item.begin()->first : body;
    StepSpec spec = reader_of(kind)(context, body, at);
    const std::string name = step_name(spec);
    if (!step_names.insert(name).second) {
      r.fail(at,
             fmt::format("two steps named '{}': give each train/test step its own name:", name));
    }
    study.steps.push_back(std::move(spec));
    study.step_lines.push_back(r.line(at));
  }
}

// parse_study_file without its last guard (below).
StudyFile read_study_file(const std::string& yaml_text, const std::filesystem::path& path) {
  const std::string source = path.string();
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  study_file_schema().check(locate_yaml(root, source), source);
  const auto base = std::filesystem::absolute(path).parent_path();
  StudyFile study;
  study.path = path;
  read_header(r, root, base, study);
  read_target(r, root["target"], base, study);
  read_sequences(r, root["sequences"], base, study);
  // Only the steps that tune need a space: a study of the default's baseline alone has none.
  if (root["space"]) study.space = root["space"];
  if (const auto objective = root["objective"]; objective && objective["align"])
    study.align = r.text(objective["align"]);
  if (const auto objectives = root["objectives"]) {
    if (root["objective"]) {
      r.fail(objectives,
             "give either 'objective' (one) or 'objectives' (several, issue 34), not both");
    }
    study.objectives = read_study_objectives(objectives, source);
    for (const auto& o : study.objectives->objectives) {
      if (o.metric == ObjectiveMetric::ate_rmse) study.align = o.align;
    }
  }
  read_steps(r, root["steps"], study);
  check_step_order(study);
  return study;
}

}  // namespace

StudyFile parse_study_file(const std::string& yaml_text, const std::filesystem::path& path) {
  try {
    return read_study_file(yaml_text, path);
  } catch (const YAML::Exception& e) {
    // A value the schema allows but yaml-cpp cannot convert (a number too large for its type,
    // say): the node's own line, not a crash.
    throw within_lines(
        InputError(path.string(), static_cast<std::size_t>(e.mark.line + 1),
                   "cannot read this value as the number or name it should be (" + e.msg + ")"),
        path.string(), yaml_text);
  } catch (const InputError& e) {
    // A mark at the end of the text (an empty value, an unclosed flow) is on its last line.
    throw within_lines(e, path.string(), yaml_text);
  }
}

StudyFile load_study_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "cannot open study file (check the path)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_study_file(text.str(), path);
}

std::string placebo_name(const StudyFile& file) {
  for (const auto& step : file.steps)
    if (const auto* sensitivity = std::get_if<SensitivityStep>(&step)) return sensitivity->placebo;
  return "";
}

}  // namespace slamtune::studyfile
