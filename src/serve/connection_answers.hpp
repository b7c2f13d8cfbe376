#pragma once
// What the server sent back on one connection: the bytes, and for each answer in order its
// status and whether a handler made it (as the server's logger sees them, so a body or a HEAD
// answer cannot be misread as a status line).

#include <string>
#include <vector>

namespace slamtune::serve {

struct ConnectionAnswers {
  std::string bytes;
  std::vector<int> statuses;
  // Per answer: whether a route matched its request and its handler ran (false for what the
  // pre-routing check refused, and for a request httplib could not parse).
  std::vector<bool> routed;
};

}  // namespace slamtune::serve
