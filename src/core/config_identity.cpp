#include "core/config_identity.hpp"

#include <bit>
#include <cstdint>
#include <functional>
#include <string>

namespace slamtune {
namespace {

std::uint64_t bits_of(const ParamValue& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b ? 1 : 0;
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::bit_cast<std::uint64_t>(*i);
  if (const auto* d = std::get_if<double>(&value)) return std::bit_cast<std::uint64_t>(*d);
  return std::hash<std::string>{}(std::get<std::string>(value));
}

bool same_value(const ParamValue& a, const ParamValue& b) {
  if (a.index() != b.index()) return false;
  if (const auto* d = std::get_if<double>(&a))
    return std::bit_cast<std::uint64_t>(*d) == std::bit_cast<std::uint64_t>(std::get<double>(b));
  return a == b;
}

}  // namespace

std::size_t ConfigIdentityHash::operator()(const Config* config) const {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto mix = [&](std::uint64_t v) {
    // splitmix64's finaliser: every input bit reaches every output bit.
    v += 0x9e3779b97f4a7c15ull + h;
    v = (v ^ (v >> 30)) * 0xbf58476d1ce4e5b9ull;
    v = (v ^ (v >> 27)) * 0x94d049bb133111ebull;
    h = v ^ (v >> 31);
  };
  for (const auto& [name, value] : *config) {
    mix(std::hash<std::string>{}(name));
    mix(value.index());
    mix(bits_of(value));
  }
  return static_cast<std::size_t>(h);
}

bool ConfigIdentityEqual::operator()(const Config* a, const Config* b) const {
  if (a->size() != b->size()) return false;
  for (auto x = a->begin(), y = b->begin(); x != a->end(); ++x, ++y)
    if (x->first != y->first || !same_value(x->second, y->second)) return false;
  return true;
}

}  // namespace slamtune
