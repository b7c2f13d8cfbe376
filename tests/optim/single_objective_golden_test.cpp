// The single-objective paths are pinned: every optimiser, driven the same way, gives the same
// event log as before multi-objective outcomes came in (issue 34), so a study stored by an older
// slamtune resumes with the same asks. The fingerprints were taken from the code before the
// vector tell; a change to any kind's asks, its tells' JSON or its digests fails here.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "optim/factory.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {
namespace {

SearchSpace golden_space() {
  return SearchSpace({Parameter::range("x", ParamType::kFloat, 0.01, 1, true),
                      Parameter::thesis("n", ParamType::kInt, ParamValue{std::int64_t{10}}),
                      Parameter::categorical("mode", {"a", "b", "c"}), Parameter::boolean("flag")});
}

double golden_objective(const Config& c) {
  const double x = std::log10(std::get<double>(c.at("x"))) + 1.0;
  const double n = static_cast<double>(std::get<std::int64_t>(c.at("n")) - 12) / 10.0;
  return x * x + n * n + (std::get<std::string>(c.at("mode")) == "b" ? 0.0 : 0.3) +
         (std::get<bool>(c.at("flag")) ? 0.1 : 0.0);
}

// FNV-1a of the event log's JSON text: the asks' digests and every told value.
std::uint64_t fingerprint(const std::vector<Event>& events) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : to_json(events).dump()) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::vector<Event> drive(const std::string& yaml) {
  auto o = make_optimizer(YAML::Load(yaml), "study.yaml", golden_space(), 11);
  for (int k = 0; k < 40 && !o->finished(); ++k) {
    for (const auto& r : o->ask(3)) {
      const bool fails = std::get<std::int64_t>(r.config.at("n")) >= 16;
      o->tell(r.id,
              fails ? Outcome::failure("crash") : Outcome::success(golden_objective(r.config)));
    }
  }
  return o->events();
}

struct Golden {
  const char* yaml;
  std::uint64_t fingerprint;
};

TEST(SingleObjectiveGolden, EveryKindKeepsItsEventLog) {
  const Golden kinds[] = {
      {"{kind: grid}", 0xa5e218f7b083b31dULL},
      {"{kind: random}", 0x622f3becc347764bULL},
      {"{kind: ga, population: 12, generations: 4}", 0x97bcb4ce90de6985ULL},
      {"{kind: hyperband, max_resource: 9}", 0xd3910f4f1344e9a8ULL},
      {"{kind: tpe, n_startup: 5}", 0xc52e55a55e82d0acULL},
      {"{kind: tpe, n_startup: 5, confirm_runs: 3}", 0xa3ca5bf42434aabaULL},
      {"{kind: bohb, max_resource: 9, iterations: 0}", 0x5a94626574c19f41ULL},
  };
  for (const auto& k : kinds) {
    const auto events = drive(k.yaml);
    EXPECT_EQ(fingerprint(events), k.fingerprint) << k.yaml;
    // And the log, written and read back, replays into a fresh optimiser.
    auto fresh = make_optimizer(YAML::Load(k.yaml), "study.yaml", golden_space(), 11);
    fresh->replay(events_from_json(nlohmann::json::parse(to_json(events).dump())));
    EXPECT_EQ(fingerprint(fresh->events()), fingerprint(events)) << k.yaml;
  }
}

}  // namespace
}  // namespace slamtune::optim
