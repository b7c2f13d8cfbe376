#pragma once
// Ablation (Fawcett & Hoos 2016): which of the parameter changes from a source config (the
// default) to a target config (the recommended one) carry the gain. A greedy path: at each
// stage every remaining single change is tried on top of the current config, all on the same
// sequences x seeds, and the one that helps most (largest mean paired log ratio
// d = log(ATE_current / ATE_candidate)) is kept, with its gain: the error reduction
// 100 (1 - exp(-mean d)) with a Student-t 95 % interval and p-value over the pairs. Keeping the
// best of k tries favours luck, so a stage's p-value is Bonferroni-corrected for its k
// candidates, and the stages' p-values are Holm-adjusted along the path: the chance that any
// change without a real effect is called significant stays <= alpha. A change whose adjusted p
// is >= alpha (or that does not reduce the error) is a passenger.
//
// Racing (optional): a stage first runs its candidates on 2 seeds per sequence, then adds one
// seed at a time; a candidate significantly worse than the stage's best so far (one-sided
// Wilcoxon on the paired log ratios, p < alpha) stops there. Dropping can only cost a change's
// chance to be kept, never admit one, and saves the runs of the hopeless.
//
// Decided from finished runs alone (like the validation race), so the pipeline, a resumed study
// and the report replay the same path. Without racing a path of k changes costs
// k + (k-1) + ... + 1 candidate configs plus the source and the config without passengers, each
// on every sequence x seed.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/paired_tests.hpp"

namespace slamtune::analysis {

// Finished runs of one config as the ablation path reads them: (sequence, repeat) -> ATE,
// nullopt when the run failed.
using RaceRuns = std::map<std::pair<std::string, std::int64_t>, std::optional<double>>;

struct AblationStage {
  std::string parameter;
  ParamValue value;
  Config config;                        // the current config after this stage
  std::size_t candidates = 0;           // single changes tried at this stage
  std::size_t raced_out = 0;            // of which stopped early (racing)
  double mean_ate = 0.0;                // of `config`, over sequences x seeds
  std::optional<PairedReduction> gain;  // against the previous stage's config
  double p_selected = 1.0;  // gain->p_value x candidates (Bonferroni for keeping the best)
  double p_holm = 1.0;      // p_selected Holm-adjusted over the path's stages
  bool passenger = true;
};

struct AblationPath {
  Config source;
  Config target;
  double source_mean_ate = 0.0;
  std::vector<AblationStage> stages;
  // The target without its passengers (source + the changes that carry the gain), re-measured
  // against the target on the same pairs; set once the path is complete and its runs are in.
  std::optional<Config> without_passengers;
  std::optional<double> without_passengers_mean_ate;
  std::optional<PairedReduction> without_passengers_vs_target;
  bool finished = false;
  struct RunRequest {
    Config config;
    std::size_t repeats = 0;  // seeds [0, repeats) on every sequence
  };
  std::vector<RunRequest> to_run;  // runs the next decision needs
  std::size_t configs_run = 0;     // distinct configs with runs so far
};

// `runs` by config_key. Failed runs make a config's mean undefined: such a candidate is never
// kept over one that ran (its pairs hold -inf).
AblationPath decide_ablation(const Config& source, const Config& target,
                             const std::vector<std::string>& sequences, std::size_t repeats,
                             double alpha, const std::map<std::string, RaceRuns>& runs,
                             bool racing = true);

}  // namespace slamtune::analysis
