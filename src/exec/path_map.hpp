#pragma once
// `--path-map FROM=TO`: a worker whose machine mounts the shared file system elsewhere than the
// driver's (/home/me/data on the laptop, /scratch/me/data on the nodes) rewrites every path the
// study names (the study file, its sequences, the target's executable and files) by prefix.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace slamtune::exec {

class PathMap {
 public:
  // Parses "FROM=TO"; throws InputError naming `source` when it is not of that form.
  void add(const std::string& mapping, const std::string& source = "--path-map");
  // The path with the longest matching FROM prefix (whole components) replaced by its TO.
  std::filesystem::path apply(const std::filesystem::path& path) const;
  bool empty() const { return mappings_.empty(); }

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> mappings_;
};

}  // namespace slamtune::exec
