#include "traj/trajectory_digest.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

namespace slamtune::traj {

namespace {

class Fnv1a64 {
 public:
  void add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
      hash_ ^= p[i];
      hash_ *= kPrime;
    }
  }
  void add(double value) {
    // +0 and -0 are different bits; a copy of a run has the same bits, so that is right here.
    unsigned char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    add(bytes, sizeof bytes);
  }
  void add_count(std::size_t n) {
    const auto count = static_cast<std::uint64_t>(n);
    add(&count, sizeof count);
  }
  std::uint64_t value() const { return hash_; }

 private:
  static constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::string trajectory_digest(const Trajectory& trajectory) {
  Fnv1a64 hash;
  hash.add_count(trajectory.stamps.size());
  for (const double stamp : trajectory.stamps) hash.add(stamp);
  hash.add_count(trajectory.positions.size());
  for (const auto& p : trajectory.positions) {
    hash.add(p.x());
    hash.add(p.y());
    hash.add(p.z());
  }
  hash.add_count(trajectory.orientations.size());
  for (const auto& q : trajectory.orientations) {
    hash.add(q.w());
    hash.add(q.x());
    hash.add(q.y());
    hash.add(q.z());
  }
  return fmt::format("{:016x}", hash.value());
}

}  // namespace slamtune::traj
