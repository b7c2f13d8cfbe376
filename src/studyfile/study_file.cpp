#include "studyfile/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "dataset/frame_range.hpp"
#include "studyfile/race_sequences.hpp"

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

// Reading YAML with every error located: file, line of the node, the key.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  std::size_t line(const YAML::Node& node) const {
    return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 0;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(source_, line(node), message);
  }

  void require_map(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) fail(node, fmt::format("{} must be a mapping (key: value)", what));
  }
  // Rejects keys outside `allowed`, naming the key and what is allowed.
  void only_keys(const YAML::Node& map, const std::string& what,
                 const std::set<std::string>& allowed) const {
    for (const auto& entry : map) {
      // `{a: 1, {b: 2}}` makes a mapping a key: say so instead of yaml-cpp's bad conversion.
      if (!entry.first.IsScalar())
        fail(entry.first, fmt::format("a key in {} must be a name, not a list or mapping (is "
                                      "a ':' or a 'name:' missing?)",
                                      what));
      const auto key = entry.first.as<std::string>();
      if (!allowed.contains(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(entry.first, fmt::format("unknown key '{}' in {} (allowed: {})", key, what, list));
      }
    }
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, fmt::format("'{}' must be a single value", key));
    return node.as<std::string>();
  }
  // A parameter value as written: a whole number, a finite number, true/false, or text.
  ParamValue value(const YAML::Node& node) const {
    const std::string word = text(node, "value");
    if (const auto i = parse_int64(word)) return *i;
    if (const auto d = parse_finite_double(word)) return *d;
    if (word == "true" || word == "false") return word == "true";
    return word;
  }
  bool flag(const YAML::Node& node, const std::string& key) const {
    const std::string word = text(node, key);
    if (word != "true" && word != "false") fail(node, fmt::format("'{}': true or false", key));
    return word == "true";
  }
  std::size_t count(const YAML::Node& node, const std::string& key, bool allow_zero) const {
    const auto value = node.IsScalar() ? parse_int64(node.as<std::string>()) : std::nullopt;
    if (!value || *value < 0 || (!allow_zero && *value == 0)) {
      fail(node, fmt::format("'{}' must be a whole number {}", key, allow_zero ? ">= 0" : ">= 1"));
    }
    return static_cast<std::size_t>(*value);
  }
  double probability(const YAML::Node& node, const std::string& key) const {
    const auto value = node.IsScalar() ? parse_finite_double(node.as<std::string>()) : std::nullopt;
    if (!value || !(*value > 0.0 && *value < 1.0)) {
      fail(node, fmt::format("'{}' must be a number strictly between 0 and 1", key));
    }
    return *value;
  }
  std::vector<std::string> names(const YAML::Node& node, const std::string& key) const {
    std::vector<std::string> out;
    if (node.IsScalar()) {
      out.push_back(node.as<std::string>());
    } else if (node.IsSequence()) {
      for (const auto& item : node) out.push_back(text(item, key));
    } else {
      fail(node, fmt::format("'{}' must be a name or a list of names", key));
    }
    return out;
  }
  IntervalKind interval(const YAML::Node& node) const {
    const std::string word = text(node, "interval");
    if (const auto kind = parse_interval_kind(word)) return *kind;
    fail(node, fmt::format("interval '{}': use t (Student t, the thesis's rule), z (normal), "
                           "log-t (t on log ATE, transformed back: positive) or bootstrap (BCa)",
                           word));
  }
  // "90s", "15m", "2h", "500ms" or a bare number of seconds.
  double seconds(const YAML::Node& node, const std::string& key) const {
    const std::string t = text(node, key);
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

// Whether two sequence entries share frames of one recording: the same name, or the same
// folder with overlapping frame ranges ("" is the whole sequence).
bool sequences_overlap(const SequenceEntry& a, const SequenceEntry& b) {
  if (a.name == b.name) return true;
  if (std::filesystem::weakly_canonical(a.path) != std::filesystem::weakly_canonical(b.path))
    return false;
  const auto range = [](const SequenceEntry& s) {
    const auto spec = dataset::parse_frame_range(s.frames, "frames of '" + s.name + "'");
    return std::pair<std::size_t, std::size_t>{
        spec.begin, spec.end.value_or(std::numeric_limits<std::size_t>::max())};
  };
  const auto [a0, a1] = range(a);
  const auto [b0, b1] = range(b);
  return a0 < b1 && b0 < a1;
}

}  // namespace

namespace {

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
  if (!root.IsMap())
    throw InputError(source, 1, "a study file is a mapping with study:, steps: ...");
  r.only_keys(root, "the study file",
              {"study", "description", "storage", "seed", "workers", "target", "sequences", "space",
               "objective", "steps"});
  const auto base = std::filesystem::absolute(path).parent_path();
  StudyFile study;
  study.path = path;
  for (const char* key : {"study", "target", "sequences", "steps"}) {
    if (!root[key]) throw InputError(source, 1, fmt::format("missing key '{}'", key));
  }
  study.name = r.text(root["study"], "study");
  if (study.name.empty() || study.name.find_first_of("/\\ \t") != std::string::npos) {
    r.fail(root["study"], "'study' must be a non-empty name without spaces or slashes");
  }
  if (root["storage"]) {
    study.storage = r.text(root["storage"], "storage");
    const std::string prefix = "sqlite:";
    if (study.storage.rfind(prefix, 0) == 0 && study.storage != "sqlite::memory:") {
      study.storage = prefix + resolve(base, study.storage.substr(prefix.size())).string();
    }
  } else {
    study.storage = "sqlite:" + (base / (study.name + ".db")).string();
  }
  if (root["seed"]) study.seed = r.count(root["seed"], "seed", true);
  if (root["workers"]) study.workers = r.count(root["workers"], "workers", false);

  // target: inline mapping, or the path of a target file.
  const auto target = root["target"];
  if (target.IsScalar()) {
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
  } else {
    r.require_map(target, "'target'");
    study.target = target;
    study.target_base_dir = base;
    study.target_source = source;
  }

  r.require_map(root["sequences"], "'sequences'");
  for (const auto& entry : root["sequences"]) {
    SequenceEntry seq;
    seq.name = entry.first.as<std::string>();
    seq.line = r.line(entry.first);
    const auto& value = entry.second;
    if (value.IsScalar()) {
      seq.path = resolve(base, value.as<std::string>());
    } else {
      r.require_map(value, fmt::format("sequence '{}'", seq.name));
      r.only_keys(value, fmt::format("sequence '{}'", seq.name), {"path", "frames"});
      if (!value["path"]) r.fail(value, fmt::format("sequence '{}' needs a path", seq.name));
      seq.path = resolve(base, r.text(value["path"], "path"));
      if (value["frames"]) seq.frames = r.text(value["frames"], "frames");
    }
    study.sequences.push_back(seq);
  }
  if (study.sequences.empty()) r.fail(root["sequences"], "'sequences' is empty");

  // Only the steps that tune need a space: a study of the default's baseline alone has none.
  if (root["space"]) {
    r.require_map(root["space"], "'space'");
    if (root["space"].size() == 0)
      r.fail(root["space"], "'space' is empty: name a parameter to tune");
    study.space = root["space"];
  }

  if (const auto objective = root["objective"]) {
    r.require_map(objective, "'objective'");
    r.only_keys(objective, "'objective'", {"metric", "align"});
    if (objective["metric"] && r.text(objective["metric"], "metric") != "ate_rmse") {
      r.fail(objective["metric"], "metric: only ate_rmse (ATE RMSE, metres) is supported");
    }
    if (objective["align"]) {
      study.align = r.text(objective["align"], "align");
      if (study.align != "se3" && study.align != "sim3") {
        r.fail(objective["align"], "align: use se3 (stereo, metric scale) or sim3 (monocular)");
      }
    }
  }

  const auto check_sequences = [&](const YAML::Node& node, const std::vector<std::string>& names,
                                   const std::string& key) {
    if (names.empty()) r.fail(node, fmt::format("'{}' is empty: name at least one sequence", key));
    std::set<std::string> seen;
    for (const auto& n : names) {
      if (!study.find_sequence(n)) {
        r.fail(node, fmt::format("'{}': sequence '{}' is not defined under sequences:", key, n));
      }
      if (!seen.insert(n).second) r.fail(node, fmt::format("'{}': sequence '{}' twice", key, n));
    }
  };

  // Baseline and test steps both run configs M times on a set of sequences with a CI.
  const auto read_repeated_runs = [&](const YAML::Node& body, const YAML::Node& at,
                                      const std::string& missing, auto& s) {
    if (!body["sequences"]) r.fail(at, missing);
    s.sequences = r.names(body["sequences"], "sequences");
    check_sequences(body["sequences"], s.sequences, "sequences");
    if (body["repeats"]) s.repeats = r.count(body["repeats"], "repeats", false);
    if (body["interval"]) s.interval = r.interval(body["interval"]);
    if (body["level"]) s.level = r.probability(body["level"], "level");
  };

  const auto steps = root["steps"];
  if (!steps.IsSequence() || steps.size() == 0) {
    r.fail(steps, "'steps' must be a non-empty list (- baseline: ..., - train: ...)");
  }
  std::set<std::string> step_names;
  for (const auto& item : steps) {
    if (!item.IsMap() || item.size() != 1) {
      r.fail(item, "each step is one key: baseline, sensitivity, train, select or test");
    }
    const auto kind = item.begin()->first.as<std::string>();
    const YAML::Node body =
        item.begin()->second.IsNull() ? YAML::Node(YAML::NodeType::Map) : item.begin()->second;
    const YAML::Node at = item.begin()->second.IsNull() ? item.begin()->first : body;
    if (!body.IsMap()) r.fail(at, fmt::format("step '{}' must be a mapping", kind));
    const std::string what = fmt::format("step '{}'", kind);
    StepSpec spec;
    if (kind == "baseline") {
      r.only_keys(body, what, {"sequences", "repeats", "interval", "level"});
      BaselineStep s;
      read_repeated_runs(body, at, "baseline needs 'sequences'", s);
      spec = s;
    } else if (kind == "sensitivity") {
      r.only_keys(body, what,
                  {"sequence", "repeats", "parameters", "placebo", "top", "alpha", "resamples",
                   "rank_by", "drop_failing_values"});
      SensitivityStep s;
      if (!body["sequence"]) r.fail(at, "sensitivity needs 'sequence'");
      s.sequence = r.text(body["sequence"], "sequence");
      check_sequences(body["sequence"], {s.sequence}, "sequence");
      if (body["repeats"]) s.repeats = r.count(body["repeats"], "repeats", false);
      if (body["parameters"]) s.parameters = r.names(body["parameters"], "parameters");
      if (body["placebo"]) s.placebo = r.text(body["placebo"], "placebo");
      if (body["top"]) s.top = r.count(body["top"], "top", true);
      if (body["alpha"]) s.alpha = r.probability(body["alpha"], "alpha");
      if (body["resamples"]) s.resamples = r.count(body["resamples"], "resamples", false);
      if (body["rank_by"]) {
        const auto rank_by = r.text(body["rank_by"], "rank_by");
        if (rank_by != "rho" && rank_by != "failure_aware") {
          r.fail(body["rank_by"],
                 "rank_by: rho (the thesis's, successful runs only) or failure_aware (failed "
                 "runs ranked worst)");
        }
        s.rank_by_failure_aware = rank_by == "failure_aware";
      }
      if (body["drop_failing_values"])
        s.drop_failing_values = r.flag(body["drop_failing_values"], "drop_failing_values");
      spec = s;
    } else if (kind == "train") {
      r.only_keys(body, what,
                  {"name", "sequences", "optimizer", "budget", "repeats", "parameters"});
      TrainStep s;
      s.line = r.line(at);
      if (body["name"]) s.name = r.text(body["name"], "name");
      if (!body["sequences"]) r.fail(at, "train needs 'sequences'");
      s.sequences = r.names(body["sequences"], "sequences");
      check_sequences(body["sequences"], s.sequences, "sequences");
      if (!body["optimizer"] || !body["optimizer"].IsMap()) {
        r.fail(at, "train needs 'optimizer: {kind: ga|grid|random|hyperband|tpe|bohb, ...}'");
      }
      s.optimizer = body["optimizer"];
      if (!body["budget"]) r.fail(at, "train needs 'budget: {runs: N}' and/or '{time: 10m}'");
      const auto budget = body["budget"];
      r.require_map(budget, "'budget'");
      r.only_keys(budget, "'budget'", {"runs", "time"});
      if (budget["runs"]) s.budget.runs = r.count(budget["runs"], "budget.runs", false);
      if (budget["time"]) s.budget.seconds = r.seconds(budget["time"], "budget.time");
      if (!s.budget.runs && !s.budget.seconds) {
        r.fail(budget, "'budget' needs runs: N (> 0) and/or time: 10m");
      }
      if (body["repeats"]) s.repeats = r.count(body["repeats"], "repeats", false);
      if (body["parameters"]) {
        const auto p = body["parameters"];
        if (p.IsScalar() && p.as<std::string>() == "sensitivity") {
          s.parameters_from_sensitivity = true;
        } else if (p.IsScalar() && p.as<std::string>() == "space") {
          s.parameters_from_sensitivity = false;
        } else {
          s.parameters = r.names(p, "parameters");
          s.parameters_from_sensitivity = false;
        }
      }
      spec = s;
    } else if (kind == "select") {
      r.only_keys(body, what, {"top", "from", "rule", "fallback"});
      SelectStep s;
      if (body["rule"] && r.text(body["rule"], "rule") != "below_default_ci") {
        r.fail(body["rule"], "rule: only below_default_ci (thesis eq. 4.1)");
      }
      if (body["top"]) s.top = r.count(body["top"], "top", true);
      if (body["from"]) s.from = r.names(body["from"], "from");
      if (body["fallback"]) {
        const auto fallback = r.text(body["fallback"], "fallback");
        if (fallback == "best") {
          s.fallback = SelectFallback::best;
        } else if (fallback != "none") {
          r.fail(body["fallback"],
                 "fallback: none (test nothing when no config passes eq. 4.1) or best (test the "
                 "best trained configs anyway, marked as not passed)");
        }
      }
      spec = s;
    } else if (kind == "test") {
      r.only_keys(body, what, {"name", "sequences", "repeats", "interval", "level"});
      TestStep s;
      if (body["name"]) s.name = r.text(body["name"], "name");
      read_repeated_runs(body, at, "test needs 'sequences' (the test set)", s);
      spec = s;
    } else if (kind == "validate") {
      r.only_keys(body, what,
                  {"name", "sequences", "candidates", "repeats", "alpha", "require_eq_4_1"});
      ValidateStep s;
      s.line = r.line(at);
      if (body["name"]) s.name = r.text(body["name"], "name");
      if (!body["sequences"]) r.fail(at, "validate needs 'sequences' (the validation set)");
      s.sequences = r.names(body["sequences"], "sequences");
      check_sequences(body["sequences"], s.sequences, "sequences");
      if (body["candidates"]) s.candidates = r.count(body["candidates"], "candidates", false);
      if (const auto repeats = body["repeats"]) {
        if (repeats.IsScalar()) {
          s.min_repeats = s.max_repeats = r.count(repeats, "repeats", false);
        } else {
          r.require_map(repeats, "'repeats'");
          r.only_keys(repeats, "'repeats'", {"min", "max", "step"});
          if (repeats["min"]) s.min_repeats = r.count(repeats["min"], "repeats.min", false);
          if (repeats["max"]) s.max_repeats = r.count(repeats["max"], "repeats.max", false);
          if (repeats["step"]) s.repeats_step = r.count(repeats["step"], "repeats.step", false);
          if (s.min_repeats > s.max_repeats) {
            r.fail(repeats,
                   fmt::format("repeats: min {} is above max {}", s.min_repeats, s.max_repeats));
          }
        }
      }
      if (body["alpha"]) s.alpha = r.probability(body["alpha"], "alpha");
      if (body["require_eq_4_1"])
        s.require_eq_4_1 = r.flag(body["require_eq_4_1"], "require_eq_4_1");
      // The sequence is the unit of evidence (method/validation_race.hpp): m validation
      // sequences give a smallest p-value of 2^-m, however many seeds each runs, and below the
      // threshold a survivor must meet, the race could only ever say "keep the default".
      const std::size_t m = s.sequences.size();
      const std::size_t needed = race_sequences_needed(s.candidates, s.looks().size(), s.alpha);
      if (m < needed) {
        const double threshold =
            s.alpha / static_cast<double>(s.candidates) / static_cast<double>(s.looks().size());
        r.fail(at, fmt::format(
                       "a race on {} validation sequence{} cannot succeed: the sequence is the "
                       "unit of evidence (seeds only reduce each sequence's noise), and {} "
                       "sequences give a smallest possible p-value of 2^-{} = {:.3g}, not below "
                       "the {:.3g} a survivor must reach (alpha {} / {} candidates / {} looks); "
                       "this race needs at least {} validation sequences: add sequences the "
                       "tuning never saw, or race fewer candidates or looks",
                       m, m == 1 ? "" : "s", m, m, std::ldexp(1.0, -static_cast<int>(m)), threshold,
                       s.alpha, s.candidates, s.looks().size(), needed));
      }
      spec = s;
    } else if (kind == "ablation") {
      r.only_keys(body, what, {"name", "sequences", "repeats", "alpha", "to", "racing"});
      AblationStep s;
      s.line = r.line(at);
      if (body["name"]) s.name = r.text(body["name"], "name");
      if (body["sequences"]) {
        s.sequences = r.names(body["sequences"], "sequences");
        check_sequences(body["sequences"], s.sequences, "sequences");
      }
      if (body["repeats"]) s.repeats = r.count(body["repeats"], "repeats", false);
      if (body["alpha"]) s.alpha = r.probability(body["alpha"], "alpha");
      if (body["racing"]) s.racing = r.flag(body["racing"], "racing");
      if (const auto to = body["to"]) {
        if (to.IsScalar() && to.as<std::string>() == "recommended") {
          s.to_recommended = true;
        } else if (to.IsMap() && to.size() > 0) {
          s.to_recommended = false;
          for (const auto& entry : to) s.to[entry.first.as<std::string>()] = r.value(entry.second);
        } else {
          r.fail(to, "to: recommended (the race's winner) or a config {name: value, ...}");
        }
      }
      if (!s.sequences.empty() && s.sequences.size() * s.repeats < 2) {
        r.fail(at, "an ablation needs at least 2 sequences x seeds to pair each change");
      }
      spec = s;
    } else {
      r.fail(item.begin()->first,
             fmt::format("unknown step '{}' (use baseline, sensitivity, train, select, validate, "
                         "test, ablation)",
                         kind));
    }
    const std::string name = step_name(spec);
    if (!step_names.insert(name).second) {
      r.fail(at,
             fmt::format("two steps named '{}': give each train/test step its own name:", name));
    }
    study.steps.push_back(std::move(spec));
    study.step_lines.push_back(r.line(at));
  }

  // Cross-step checks: what a step needs from an earlier one.
  // The sequences that chose the config (sensitivity and training) and those that chose among
  // the candidates (validation): a validation or test sequence must be none of them, by name or
  // by the same frames of the same recording.
  std::set<std::string> tuned, validated;
  for (const auto& step : study.steps) {
    if (const auto* t = std::get_if<TrainStep>(&step))
      tuned.insert(t->sequences.begin(), t->sequences.end());
    if (const auto* s = std::get_if<SensitivityStep>(&step)) tuned.insert(s->sequence);
  }
  const auto require_held_out = [&](const std::vector<std::string>& names, std::size_t line,
                                    const std::string& role, const std::set<std::string>& seen,
                                    const char* seen_role) {
    for (const auto& name : names) {
      for (const auto& other : seen) {
        if (sequences_overlap(*study.find_sequence(name), *study.find_sequence(other))) {
          throw InputError(
              source, line,
              fmt::format("{} sequence '{}' {} '{}', which {}: a {} sequence must be one the "
                          "earlier steps never saw (define another sequence, or other frames)",
                          role, name, name == other ? "is" : "covers the frames of", other,
                          seen_role, role));
        }
      }
    }
  };
  std::set<std::string> baselined;
  std::set<std::string> trained;
  bool has_select = false;
  for (std::size_t i = 0; i < study.steps.size(); ++i) {
    const auto& step = study.steps[i];
    const auto line = study.step_lines[i];
    if (const auto* b = std::get_if<BaselineStep>(&step)) {
      baselined.insert(b->sequences.begin(), b->sequences.end());
    } else if (const auto* t = std::get_if<TrainStep>(&step)) {
      trained.insert(t->name);
      if (t->sequences.size() > 1) {
        for (const auto& s : t->sequences) {
          if (!baselined.contains(s)) {
            throw InputError(source, line,
                             fmt::format("train '{}' on several sequences divides by the "
                                         "default's mean on each: add '{}' to an earlier "
                                         "baseline step",
                                         t->name, s));
          }
        }
      }
    } else if (const auto* s = std::get_if<SelectStep>(&step)) {
      has_select = true;
      if (trained.empty()) throw InputError(source, line, "select needs an earlier train step");
      for (const auto& from : s->from) {
        if (!trained.contains(from)) {
          throw InputError(source, line, fmt::format("select from '{}': no such train step", from));
        }
      }
      // Eq. 4.1 compares with l_d of the training sequences.
      for (const auto& other : study.steps) {
        if (const auto* train = std::get_if<TrainStep>(&other)) {
          if (!s->from.empty() &&
              std::find(s->from.begin(), s->from.end(), train->name) == s->from.end()) {
            continue;
          }
          for (const auto& seq : train->sequences) {
            if (!baselined.contains(seq)) {
              throw InputError(source, line,
                               fmt::format("select compares with the default's CI on '{}': add it "
                                           "to an earlier baseline step",
                                           seq));
            }
          }
        }
      }
    } else if (const auto* ablation = std::get_if<AblationStep>(&step)) {
      if ((ablation->to_recommended || ablation->sequences.empty()) && validated.empty()) {
        throw InputError(source, line,
                         "ablation 'to: recommended' (and its default sequences) needs an "
                         "earlier validate step; give 'to: {...}' and 'sequences: [...]'");
      }
      if (ablation->sequences.empty() && validated.size() * ablation->repeats < 2) {
        throw InputError(source, line,
                         "an ablation needs at least 2 sequences x seeds to pair each change");
      }
    } else if (const auto* validate = std::get_if<ValidateStep>(&step)) {
      if (!has_select) throw InputError(source, line, "validate needs an earlier select step");
      validated.insert(validate->sequences.begin(), validate->sequences.end());
      require_held_out(validate->sequences, line, "validation", tuned, "tunes the parameters");
    } else if (const auto* test = std::get_if<TestStep>(&step)) {
      if (!has_select) throw InputError(source, line, "test needs an earlier select step");
      require_held_out(test->sequences, line, "test", tuned, "tunes the parameters");
      require_held_out(test->sequences, line, "test", validated, "validates the candidates");
      for (const auto& seq : test->sequences) {
        if (!baselined.contains(seq)) {
          throw InputError(source, line,
                           fmt::format("test scores against the default's CI on '{}': add it to "
                                       "an earlier baseline step",
                                       seq));
        }
      }
    }
  }
  for (std::size_t i = 0; i < study.steps.size() && !study.space.IsMap(); ++i) {
    const auto& step = study.steps[i];
    if (std::holds_alternative<SensitivityStep>(step) || std::holds_alternative<TrainStep>(step) ||
        std::holds_alternative<AblationStep>(step)) {
      throw InputError(source, study.step_lines[i],
                       fmt::format("{} '{}' changes parameters: add 'space:', the parameters to "
                                   "tune (only a study of baseline steps has none)",
                                   std::holds_alternative<SensitivityStep>(step) ? "sensitivity"
                                   : std::holds_alternative<TrainStep>(step)     ? "train"
                                                                                 : "ablation",
                                   step_name(step)));
    }
  }
  return study;
}

}  // namespace

StudyFile parse_study_file(const std::string& yaml_text, const std::filesystem::path& path) {
  try {
    return read_study_file(yaml_text, path);
  } catch (const YAML::Exception& e) {
    // A node of another kind than the reader asked for (a list or mapping where one value
    // belongs, as `{a: 1, {b: 2}}` makes), wherever it is: the node's own line, not a crash.
    throw InputError(path.string(), static_cast<std::size_t>(e.mark.line + 1),
                     "cannot read this value as a single name or number: is a list or mapping "
                     "where one value belongs, or a ':' missing? (" +
                         e.msg + ")");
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
