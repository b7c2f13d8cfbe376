#include "exec/path_map.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace slamtune::exec {

void PathMap::add(const std::string& mapping, const std::string& source) {
  const auto equals = mapping.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == mapping.size()) {
    throw InputError(
        source, 0,
        fmt::format("'{}' is not FROM=TO (e.g. /home/me/data=/scratch/me/data)", mapping));
  }
  const std::filesystem::path from =
      std::filesystem::path(mapping.substr(0, equals)).lexically_normal();
  const std::filesystem::path to =
      std::filesystem::path(mapping.substr(equals + 1)).lexically_normal();
  if (!from.is_absolute() || !to.is_absolute()) {
    throw InputError(source, 0, fmt::format("'{}': both sides must be absolute paths", mapping));
  }
  mappings_.emplace_back(from, to);
}

std::filesystem::path PathMap::apply(const std::filesystem::path& path) const {
  const auto normal = path.lexically_normal();
  const std::pair<std::filesystem::path, std::filesystem::path>* best = nullptr;
  std::size_t best_depth = 0;
  for (const auto& mapping : mappings_) {
    // Component-wise prefix: /data maps /data/kitti, never /database.
    auto p = normal.begin();
    std::size_t depth = 0;
    bool prefix = true;
    for (const auto& part : mapping.first) {
      if (part.empty()) continue;  // a trailing separator
      if (p == normal.end() || *p != part) {
        prefix = false;
        break;
      }
      ++p;
      ++depth;
    }
    if (prefix && depth > best_depth) {
      best = &mapping;
      best_depth = depth;
    }
  }
  if (!best) return path;
  std::filesystem::path out = best->second;
  auto p = normal.begin();
  for (std::size_t i = 0; i < best_depth; ++i) ++p;
  for (; p != normal.end(); ++p) out /= *p;
  return out;
}

}  // namespace slamtune::exec
