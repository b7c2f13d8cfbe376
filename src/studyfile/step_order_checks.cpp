#include "studyfile/step_order_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "core/input_error.hpp"
#include "dataset/frame_range.hpp"

namespace slamtune::studyfile {
namespace {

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

// The walk over the steps in order, with what the earlier ones did.
class StepOrder {
 public:
  explicit StepOrder(const StudyFile& study) : study_(study), source_(study.path.string()) {
    // The sequences that chose the config (sensitivity and training): a validation or test
    // sequence must be none of them.
    for (const auto& step : study.steps) {
      if (const auto* t = std::get_if<TrainStep>(&step))
        tuned_.insert(t->sequences.begin(), t->sequences.end());
      if (const auto* s = std::get_if<SensitivityStep>(&step)) tuned_.insert(s->sequence);
    }
  }

  void check(const StepSpec& step, std::size_t line) {
    line_ = line;
    if (const auto* b = std::get_if<BaselineStep>(&step)) {
      baselined_.insert(b->sequences.begin(), b->sequences.end());
    } else if (const auto* t = std::get_if<TrainStep>(&step)) {
      check_train(*t);
    } else if (const auto* s = std::get_if<SelectStep>(&step)) {
      check_select(*s);
    } else if (const auto* a = std::get_if<AblationStep>(&step)) {
      check_ablation(*a);
    } else if (const auto* v = std::get_if<ValidateStep>(&step)) {
      if (!has_select_) fail("validate needs an earlier select step");
      validated_.insert(v->sequences.begin(), v->sequences.end());
      require_held_out(v->sequences, "validation", tuned_, "tunes the parameters");
    } else if (const auto* test = std::get_if<TestStep>(&step)) {
      check_test(*test);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(source_, line_, message);
  }

  void check_train(const TrainStep& t) {
    trained_.insert(t.name);
    if (t.sequences.size() <= 1) return;
    for (const auto& s : t.sequences) {
      if (!baselined_.contains(s)) {
        fail(
            fmt::format("train '{}' on several sequences divides by the default's mean on "
                        "each: add '{}' to an earlier baseline step",
                        t.name, s));
      }
    }
  }

  void check_select(const SelectStep& s) {
    has_select_ = true;
    if (trained_.empty()) fail("select needs an earlier train step");
    for (const auto& from : s.from) {
      if (!trained_.contains(from)) fail(fmt::format("select from '{}': no such train step", from));
    }
    // Eq. 4.1 compares with l_d of the training sequences.
    for (const auto& other : study_.steps) {
      const auto* train = std::get_if<TrainStep>(&other);
      if (!train ||
          (!s.from.empty() && std::find(s.from.begin(), s.from.end(), train->name) == s.from.end()))
        continue;
      for (const auto& seq : train->sequences) {
        if (!baselined_.contains(seq)) {
          fail(
              fmt::format("select compares with the default's CI on '{}': add it to an "
                          "earlier baseline step",
                          seq));
        }
      }
    }
  }

  void check_ablation(const AblationStep& a) const {
    if ((a.to_recommended || a.sequences.empty()) && validated_.empty()) {
      fail(
          "ablation 'to: recommended' (and its default sequences) needs an earlier validate "
          "step; give 'to: {...}' and 'sequences: [...]'");
    }
    if (a.sequences.empty() && validated_.size() * a.repeats < 2) {
      fail("an ablation needs at least 2 sequences x seeds to pair each change");
    }
  }

  void check_test(const TestStep& test) const {
    if (!has_select_) fail("test needs an earlier select step");
    require_held_out(test.sequences, "test", tuned_, "tunes the parameters");
    require_held_out(test.sequences, "test", validated_, "validates the candidates");
    for (const auto& seq : test.sequences) {
      if (!baselined_.contains(seq)) {
        fail(
            fmt::format("test scores against the default's CI on '{}': add it to an earlier "
                        "baseline step",
                        seq));
      }
    }
  }

  void require_held_out(const std::vector<std::string>& names, const std::string& role,
                        const std::set<std::string>& seen, const char* seen_role) const {
    for (const auto& name : names) {
      for (const auto& other : seen) {
        if (!sequences_overlap(*study_.find_sequence(name), *study_.find_sequence(other))) continue;
        fail(fmt::format(
            "{} sequence '{}' {} '{}', which {}: a {} sequence must be one the "
            "earlier steps never saw (define another sequence, or other frames)",
            role, name, name == other ? "is" : "covers the frames of", other, seen_role, role));
      }
    }
  }

  const StudyFile& study_;
  std::string source_;
  std::size_t line_ = 0;
  std::set<std::string> tuned_, validated_, baselined_, trained_;
  bool has_select_ = false;
};

// Only a study of baseline steps has no space: the others change parameters.
void require_space(const StudyFile& study) {
  if (study.space.IsMap()) return;
  for (std::size_t i = 0; i < study.steps.size(); ++i) {
    const auto& step = study.steps[i];
    const char* kind = std::holds_alternative<SensitivityStep>(step) ? "sensitivity"
                       : std::holds_alternative<TrainStep>(step)     ? "train"
                       : std::holds_alternative<AblationStep>(step)  ? "ablation"
                                                                     : nullptr;
    if (!kind) continue;
    throw InputError(study.path.string(), study.step_lines[i],
                     fmt::format("{} '{}' changes parameters: add 'space:', the parameters to "
                                 "tune (only a study of baseline steps has none)",
                                 kind, step_name(step)));
  }
}

}  // namespace

void check_step_order(const StudyFile& study) {
  StepOrder order(study);
  for (std::size_t i = 0; i < study.steps.size(); ++i)
    order.check(study.steps[i], study.step_lines[i]);
  require_space(study);
}

}  // namespace slamtune::studyfile
