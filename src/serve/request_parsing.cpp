#include "serve/request_parsing.hpp"

#include <fmt/format.h>

#include <charconv>
#include <string_view>

namespace slamtune::serve {
namespace {

// The one value of a parameter; BadRequest when it is given twice (which one would count?).
const std::string* single(const std::multimap<std::string, std::string>& params,
                          const std::string& name) {
  const auto [first, last] = params.equal_range(name);
  if (first == last) return nullptr;
  if (std::next(first) != last) throw BadRequest(fmt::format("'{}' is given twice", name));
  return &first->second;
}

// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most
// U+10FFFF), as the JSON of an answer must be.
bool is_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    std::size_t length = 0;
    char32_t code = 0;
    if (byte < 0x80) {
      ++i;
      continue;
    } else if ((byte & 0xE0) == 0xC0) {
      length = 2, code = byte & 0x1F;
    } else if ((byte & 0xF0) == 0xE0) {
      length = 3, code = byte & 0x0F;
    } else if ((byte & 0xF8) == 0xF0) {
      length = 4, code = byte & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    static constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF))
      return false;
    i += length;
  }
  return true;
}

// A parameter whose value the answer shows (step, q): it must be text an answer can hold.
const std::string* single_text(const std::multimap<std::string, std::string>& params,
                               const std::string& name) {
  const auto* value = single(params, name);
  if (value && !is_utf8(*value)) {
    throw BadRequest(
        fmt::format("'{}' is not UTF-8 text (percent-encode its bytes as UTF-8)", name));
  }
  return value;
}

}  // namespace

std::int64_t parse_whole_number(const std::string& text, const std::string& what, std::int64_t low,
                                std::int64_t high) {
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc{} || stop != end || value < low || value > high) {
    throw BadRequest(
        fmt::format("{} '{}' is not a whole number from {} to {}", what, text, low, high));
  }
  return value;
}

storage::TrialQuery parse_trial_query(const std::multimap<std::string, std::string>& params) {
  storage::TrialQuery query;
  if (const auto* step = single_text(params, "step"); step && !step->empty()) query.step = *step;
  if (const auto* state = single(params, "state"); state && !state->empty()) {
    query.state = storage::parse_trial_state(*state);
    if (!query.state) {
      throw BadRequest(fmt::format(
          "state '{}' is not one of pending, running, complete, failed, pruned", *state));
    }
  }
  if (const auto* text = single_text(params, "q")) {
    if (text->size() > 200) throw BadRequest("q is longer than 200 characters");
    query.config_contains = *text;
  }
  if (const auto* sort = single(params, "sort"); sort && !sort->empty()) {
    const auto parsed = storage::parse_trial_sort(*sort);
    if (!parsed) {
      throw BadRequest(
          fmt::format("sort '{}' is not one of number, objective, state, finished_at", *sort));
    }
    query.sort = *parsed;
  }
  if (const auto* order = single(params, "order"); order && !order->empty()) {
    if (*order != "asc" && *order != "desc") {
      throw BadRequest(fmt::format("order '{}' is not asc or desc", *order));
    }
    query.descending = *order == "desc";
  }
  if (const auto* offset = single(params, "offset"); offset && !offset->empty()) {
    query.offset = parse_whole_number(*offset, "offset", 0, 1'000'000'000'000);
  }
  if (const auto* limit = single(params, "limit"); limit && !limit->empty()) {
    query.limit = parse_whole_number(*limit, "limit", 1, kMaxTrialPageRows);
  }
  return query;
}

}  // namespace slamtune::serve
