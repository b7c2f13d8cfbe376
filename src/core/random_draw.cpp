#include "core/random_draw.hpp"

#include <cmath>
#include <numbers>

namespace slamtune {
namespace {
// __extension__ keeps -Wpedantic quiet about the (GCC/Clang) 128-bit integer.
__extension__ using Uint128 = unsigned __int128;
}  // namespace

double draw_unit(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::uint64_t draw_index(Rng& rng, std::uint64_t n) {
  // Lemire: multiply into 128 bits, reject the few low products that would bias the result.
  Uint128 product = static_cast<Uint128>(rng()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<Uint128>(rng()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

double draw_normal(Rng& rng) {
  // 1 - u is in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - draw_unit(rng);
  const double u2 = draw_unit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace slamtune
