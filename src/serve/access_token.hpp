#pragma once
// The token check of `slamtune serve --token T`: a request carries T as
// "Authorization: Bearer T", as header "X-Slamtune-Token: T", or as cookie slamtune_token=T
// (what a browser keeps after the first visit with ?token=T). Compared in constant time.

#include <string>
#include <string_view>

namespace slamtune::serve {

inline constexpr std::string_view kTokenCookie = "slamtune_token";

bool same_token(std::string_view given, std::string_view expected);
// The value of cookie `name` in a Cookie header ("a=1; b=2"), or "".
std::string cookie_value(std::string_view cookie_header, std::string_view name);

struct TokenSources {
  std::string authorization;  // header values as sent ("" when absent)
  std::string token_header;
  std::string cookie;
  std::string query_token;  // ?token= on the URL
};
bool request_has_token(const TokenSources& sources, std::string_view expected);

}  // namespace slamtune::serve
