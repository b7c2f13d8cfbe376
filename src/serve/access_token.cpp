#include "serve/access_token.hpp"

namespace slamtune::serve {

bool same_token(std::string_view given, std::string_view expected) {
  // Every byte is looked at whatever matches, so the time does not tell how much was right.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    const unsigned char e = i < expected.size() ? static_cast<unsigned char>(expected[i]) : 0;
    diff |= static_cast<unsigned char>(static_cast<unsigned char>(given[i]) ^ e);
  }
  return diff == 0 && !expected.empty();
}

std::string cookie_value(std::string_view cookie_header, std::string_view name) {
  std::size_t at = 0;
  while (at < cookie_header.size()) {
    auto end = cookie_header.find(';', at);
    if (end == std::string_view::npos) end = cookie_header.size();
    auto pair = cookie_header.substr(at, end - at);
    while (!pair.empty() && pair.front() == ' ') pair.remove_prefix(1);
    const auto eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == name) {
      return std::string(pair.substr(eq + 1));
    }
    at = end + 1;
  }
  return {};
}

bool request_has_token(const TokenSources& sources, std::string_view expected) {
  constexpr std::string_view bearer = "Bearer ";
  bool ok = false;
  if (sources.authorization.starts_with(bearer)) {
    ok |= same_token(std::string_view(sources.authorization).substr(bearer.size()), expected);
  }
  ok |= !sources.token_header.empty() && same_token(sources.token_header, expected);
  ok |= same_token(cookie_value(sources.cookie, kTokenCookie), expected);
  ok |= !sources.query_token.empty() && same_token(sources.query_token, expected);
  return ok;
}

}  // namespace slamtune::serve
