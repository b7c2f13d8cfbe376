#include "optim/grid_search.hpp"

namespace slamtune::optim {

GridSearch::GridSearch(SearchSpace space) : Optimizer(std::move(space)) {
  size_ = this->space().grid_size();
}

std::vector<Optimizer::Proposal> GridSearch::propose(std::size_t n, TrialId /*first_id*/) {
  std::vector<Proposal> proposals;
  while (proposals.size() < n && next_ < size_) {
    proposals.push_back({space().grid_point(next_++), fixed_fidelity()});
  }
  return proposals;
}

}  // namespace slamtune::optim
