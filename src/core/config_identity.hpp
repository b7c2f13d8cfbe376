#pragma once
// A config as the key of a hash index without its text: config_key() builds a string per
// config, and a train step of a million trials would build a million just to find duplicates.
// Two configs are the same when they have the same names and values of the same types (doubles
// by their bits, so -0.0 and 0.0 differ, as their config_key texts do).

#include <cstddef>

#include "core/config.hpp"

namespace slamtune {

struct ConfigIdentityHash {
  std::size_t operator()(const Config* config) const;
};

struct ConfigIdentityEqual {
  bool operator()(const Config* a, const Config* b) const;
};

}  // namespace slamtune
