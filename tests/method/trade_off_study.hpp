#pragma once
// A whole study that trades accuracy for speed, on the model target of trade_off_target.hpp:
// baseline, NSGA-II training on ATE and CPU seconds per frame, selection of the front, the
// trade-off race on eight validation sequences and a test on three (issue 34). Shared by the
// pipeline's and the report's tests.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "method/pipeline.hpp"
#include "method/study_results.hpp"
#include "trade_off_target.hpp"

namespace slamtune::method::testing {

inline const std::vector<std::string> kValidation = {"val-a", "val-b", "val-c", "val-d",
                                                     "val-e", "val-f", "val-g", "val-h"};
inline const std::vector<std::string> kTest = {"test-a", "test-b", "test-c"};

inline std::string study_text(const std::string& validate_extra,
                              const std::string& a_default = "1.0", std::uint64_t seed = 5) {
  std::string sequences = "  train: /data/train\n";
  for (const auto& s : kValidation) sequences += fmt::format("  {}: /data/{}\n", s, s);
  for (const auto& s : kTest) sequences += fmt::format("  {}: /data/{}\n", s, s);
  return fmt::format(R"(study: fast
seed: {}
target: {{kind: stvo}}
sequences:
{}space:
  a: {{type: float, default: {}, min: 0.5, max: 2.0}}
objectives:
  - {{metric: ate_rmse}}
  - {{metric: cpu_seconds_per_frame}}
steps:
  - baseline: {{sequences: [train, test-a, test-b, test-c], repeats: 8}}
  - train: {{name: mo, sequences: [train], optimizer: {{kind: nsga2, population: 8, generations: 4}},
            budget: {{runs: 32}}, parameters: space}}
  - select: {{}}
  - validate: {{sequences: [{}], candidates: 5, repeats: {{min: 2, max: 4, step: 2}}{}}}
  - test: {{name: held-out, sequences: [test-a, test-b, test-c], repeats: 8}}
)",
                     seed, sequences, a_default, fmt::join(kValidation, ", "), validate_extra);
}

inline exec::StudyInputs inputs() {
  exec::StudyInputs s;
  s.space.add(Parameter::range("a", ParamType::kFloat, 0.5, 2.0));
  s.sequences["train"] = {"train", "/data/train", 0, 100, 100};
  for (const auto& name : kValidation) s.sequences[name] = {name, "/data/" + name, 0, 100, 100};
  for (const auto& name : kTest) s.sequences[name] = {name, "/data/" + name, 0, 100, 100};
  return s;
}

inline double a_of(const Config& config) {
  return to_double(config.at("a"));
}

struct RanStudy {
  studyfile::StudyFile file;
  std::unique_ptr<storage::Storage> storage;
  StudyResults results;
  std::string log;
};

// The whole study on the target `make(storage)` returns, in a storage of its own in memory.
template <class MakeTarget>
RanStudy run_study_on(const std::string& text, MakeTarget make) {
  RanStudy out{studyfile::parse_study_file(text, "/tmp/fast.yaml"),
               storage::open_storage("sqlite::memory:"),
               {},
               {}};
  auto target = make(*out.storage);
  std::ostringstream log;
  Pipeline(out.file, inputs(), *out.storage, *target, log, false).run();
  out.log = log.str();
  out.results = collect_results(out.file, *out.storage);
  return out;
}

inline RanStudy run_trade_off_study(const std::string& text, double default_a = 1.0) {
  // ATE = 0.5 + 0.2 (a - 0.7)^2: the default a = 1 has 0.518; within a 10 % margin (0.570)
  // lie a <= 1.29, and every a > 1 is faster (CPU time 2 / a).
  return run_study_on(text, [&](storage::Storage& storage) {
    return std::make_unique<TradeOffTarget>(storage, 0.2, default_a);
  });
}

}  // namespace slamtune::method::testing
