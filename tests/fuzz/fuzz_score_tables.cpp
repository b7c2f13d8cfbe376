// The CSV tables of `slamtune rates` (--default, --candidates) and `slamtune spearman`, through
// the functions the verbs call on the file. Each is read or rejected with InputError naming a
// line of the file.
#include <cstdint>

#include "fuzz_support.hpp"
#include "method/score_tables.hpp"

namespace {

using namespace slamtune;

const std::vector<method::DefaultInterval>& references() {
  static const auto refs = [] {
    const auto file =
        fuzz::write_input("default.csv", "sequence,lower,upper\n00,1.0,2.0\n01,0.5,0.7\n");
    return method::read_default_intervals(file.string());
  }();
  return refs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = fuzz::as_text(data, size);
  const auto& refs = references();
  const auto file = fuzz::write_input("table.csv", text);
  const auto check = [&](auto&& read) {
    try {
      read();
    } catch (const InputError& e) {
      fuzz::check_rejection(e, file.string(), text);
    }
  };
  check([&] { method::read_default_intervals(file.string()); });
  check([&] { method::read_default_intervals(file.string(), IntervalKind::log_t); });
  check([&] { method::read_and_score_candidates(file.string(), refs); });
  check([&] { method::read_sweep(file.string()); });
  return 0;
}
