#include "method/optimizer_check.hpp"

#include <variant>

#include "core/random.hpp"
#include "optim/factory.hpp"

namespace slamtune::method {

void check_train_optimizers(const studyfile::StudyFile& file, const SearchSpace& space) {
  const std::string placebo = studyfile::placebo_name(file);
  for (const auto& step : file.steps) {
    const auto* train = std::get_if<studyfile::TrainStep>(&step);
    if (!train) continue;
    SearchSpace tuned;
    for (const auto& name : train->parameters) {
      if (const auto* parameter = space.find(name)) tuned.add(*parameter);
    }
    if (train->parameters.empty()) {
      for (const auto& parameter : space.parameters())
        if (parameter.name() != placebo) tuned.add(parameter);
    }
    if (tuned.size() > 0)
      (void)optim::make_optimizer(train->optimizer, file.path.string(), tuned,
                                  derive_seed(file.seed, 7), file.objective_count());
  }
}

}  // namespace slamtune::method
