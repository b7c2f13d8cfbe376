#include "cli/verb_registry.hpp"

namespace slamtune::cli {

std::vector<Verb>& verb_registry() {
  static std::vector<Verb> verbs;  // function-local: safe against static-init order
  return verbs;
}

VerbRegistrar::VerbRegistrar(int order, std::string name, VerbFactory add) {
  verb_registry().push_back(Verb{order, std::move(name), std::move(add)});
}

}  // namespace slamtune::cli
