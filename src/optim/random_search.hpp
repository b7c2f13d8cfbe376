#pragma once
// Random search (thesis 3.4.2): uniform samples of the space, never the same config twice until
// every config of a finite space has been asked (then it is finished). A space with a float
// range is infinite: it never finishes, and a repeat is practically impossible.

#include <unordered_set>

#include "core/random.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {

class RandomSearch final : public Optimizer {
 public:
  RandomSearch(SearchSpace space, std::uint64_t seed);

  std::string_view kind() const override { return "random"; }
  // Values never steer it, so any number of objectives (and constraints) will do.
  bool multi_objective() const override { return true; }
  bool search_finished() const override;

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord&) override {}
  Config draw_unseen();

  Rng rng_;
  std::optional<std::uint64_t> cardinality_;
  std::unordered_set<std::string> seen_;
  // Once most of a finite space is used, the unused configs are listed and dealt out in a
  // shuffled order, so the last ones do not take ever longer rejection loops.
  bool dealing_ = false;
  std::vector<std::uint64_t> remaining_;
};

}  // namespace slamtune::optim
