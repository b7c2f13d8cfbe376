#pragma once
// Reading what a request asks for, strictly: an id, a trial number or a query parameter that
// is not exactly what it should be is a BadRequest (HTTP 400) naming the parameter, never a
// guess and never a crash.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::serve {

struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A whole decimal number in [low, high]; BadRequest naming `what` otherwise.
std::int64_t parse_whole_number(const std::string& text, const std::string& what, std::int64_t low,
                                std::int64_t high);

// ?step=S&state=complete&q=TEXT&sort=objective&order=desc&offset=0&limit=50 (all optional).
inline constexpr std::int64_t kMaxTrialPageRows = 1000;
storage::TrialQuery parse_trial_query(const std::multimap<std::string, std::string>& params);

}  // namespace slamtune::serve
