#pragma once
// Grid search (thesis 3.4.1): the Cartesian product of every parameter's grid_values(), in a
// stable order (the first parameter varies slowest). The thesis stops it on a time budget long
// before the 21^5 points are done; the budget lives in the caller, the grid says when it is
// exhausted.

#include "optim/optimizer.hpp"

namespace slamtune::optim {

class GridSearch final : public Optimizer {
 public:
  explicit GridSearch(SearchSpace space);

  std::string_view kind() const override { return "grid"; }
  // Values never steer it, so any number of objectives (and constraints) will do.
  bool multi_objective() const override { return true; }
  bool search_finished() const override { return next_ >= size_; }
  std::uint64_t grid_size() const { return size_; }

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  // A grid's points come in a fixed order, whatever the outcomes.
  std::size_t search_proposals_independent_of_outcomes() const override {
    return static_cast<std::size_t>(size_ - next_);
  }
  void observe(const TrialRecord&) override {}

  std::uint64_t size_ = 0;
  std::uint64_t next_ = 0;
};

}  // namespace slamtune::optim
