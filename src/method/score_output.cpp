#include "method/score_output.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace slamtune::method {

namespace {

std::size_t name_width(const std::vector<CandidateScore>& scores) {
  std::size_t width = 6;
  for (const auto& s : scores) width = std::max(width, s.name.size());
  return width;
}

nlohmann::json measurement_json(const Measurement& m) {
  switch (m.kind) {
    case Measurement::Kind::single_run:
      return {{"ate", m.value}};
    case Measurement::Kind::interval:
      return {{"mean", m.value}, {"lower", m.lower}, {"upper", m.upper}};
    case Measurement::Kind::failed:
      break;
  }
  return {{"failed", true}};
}

}  // namespace

std::string rates_text(const std::vector<CandidateScore>& scores,
                       const std::vector<DefaultInterval>& references) {
  const std::size_t w = name_width(scores);
  std::string out = fmt::format("{:<{}}  {:>7} {:>7} {:>7} {:>7} {:>7}\n", "config", w, "Do%",
                                "Dp%", "Du%", "Ds%", "Df%");
  for (const auto& s : scores) {
    out += fmt::format("{:<{}}  {:>7.2f} {:>7.2f} {:>7.2f} {:>7.2f} {:>7.2f}\n", s.name, w,
                       s.rates.optimal, s.rates.proximal, s.rates.under_performing, s.rates.success,
                       s.rates.failure);
  }
  out += "\nerror reduction % (100 (x_d - x_c) / x_d; 0.00 inside the default CI)\n";
  out += fmt::format("{:<{}}", "config", w);
  std::size_t cell = 8;
  for (const auto& r : references) cell = std::max(cell, r.sequence.size() + 1);
  for (const auto& r : references) out += fmt::format(" {:>{}}", r.sequence, cell);
  out += "\n";
  for (const auto& s : scores) {
    out += fmt::format("{:<{}}", s.name, w);
    for (const auto& e : s.error_reductions) {
      out += e ? fmt::format(" {:>{}.2f}", *e, cell) : fmt::format(" {:>{}}", "failed", cell);
    }
    out += "\n";
  }
  return out;
}

nlohmann::json rates_json(const std::vector<CandidateScore>& scores,
                          const std::vector<DefaultInterval>& references) {
  nlohmann::json defaults = nlohmann::json::array();
  for (const auto& r : references) {
    defaults.push_back({{"sequence", r.sequence},
                        {"mean", r.mean},
                        {"lower", r.lower},
                        {"upper", r.upper},
                        {"runs", r.runs},
                        {"failures", r.failures}});
  }
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& s : scores) {
    nlohmann::json per_sequence = nlohmann::json::array();
    for (std::size_t i = 0; i < references.size(); ++i) {
      nlohmann::json entry = measurement_json(s.measurements[i]);
      entry["sequence"] = references[i].sequence;
      entry["verdict"] = to_string(s.verdicts[i]);
      entry["error_reduction"] =
          s.error_reductions[i] ? nlohmann::json(*s.error_reductions[i]) : nlohmann::json();
      per_sequence.push_back(entry);
    }
    configs.push_back({{"config", s.name},
                       {"optimal", s.rates.optimal},
                       {"proximal", s.rates.proximal},
                       {"under_performing", s.rates.under_performing},
                       {"success", s.rates.success},
                       {"failure", s.rates.failure},
                       {"sequences", per_sequence}});
  }
  return {{"defaults", defaults}, {"configs", configs}};
}

std::string sensitivity_text(const std::vector<analysis::ParameterInfluence>& influences) {
  std::size_t w = 9;
  for (const auto& p : influences) w = std::max(w, p.parameter.size());
  std::string out = fmt::format(
      "{:>4}  {:<{}}  {:>8} {:>4} {:>9} {:>7}  {:>19}  {:>6}  {:>8}  {}\n", "rank", "parameter", w,
      "rho", "sign", "p", "method", "95% bootstrap CI", "values", "rho_fail", "verdict");
  for (const auto& p : influences) {
    if (!p.rho_defined()) {
      out += fmt::format("{:>4}  {:<{}}  {:>8} {:>4} {:>9} {:>7}  {:>19}  {:>6}  {:>8}  {}{}\n",
                         p.rank, p.parameter, w, "-", "-", "-", "-", "-", p.points.size(), "-",
                         p.verdict(), p.selected ? "" : " (not in top k)");
      continue;
    }
    const char* sign = p.sign() > 0 ? "+" : (p.sign() < 0 ? "-" : "0");
    out += fmt::format(
        "{:>4}  {:<{}}  {:>8.5f} {:>4} {:>9.4g} {:>7}  [{:>8.4f}, {:>8.4f}]  {:>6}  {:>8.5f}  "
        "{}{}\n",
        p.rank, p.parameter, w, p.test.rho, sign, p.test.p_value, to_string(p.test.method),
        p.interval.lower, p.interval.upper, p.points.size(), p.failure_aware.rho, p.verdict(),
        p.selected ? "" : " (not in top k)");
  }
  return out;
}

nlohmann::json sensitivity_json(const std::vector<analysis::ParameterInfluence>& influences) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : influences) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& v : p.points) {
      points.push_back({{"value", v.value},
                        {"mean_ate", v.mean_ate},
                        {"runs", v.runs},
                        {"failures", v.failures}});
    }
    out.push_back({{"rank", p.rank},
                   {"parameter", p.parameter},
                   {"rho", p.test.rho},
                   {"abs_rho", std::abs(p.test.rho)},
                   {"sign", p.sign()},
                   {"p_value", p.test.p_value},
                   {"p_method", to_string(p.test.method)},
                   {"ci_lower", p.interval.lower},
                   {"ci_upper", p.interval.upper},
                   {"ci_level", p.interval.level},
                   {"significant", p.significant},
                   {"selected", p.selected},
                   {"verdict", p.verdict()},
                   {"points", points}});
    if (!p.rho_defined()) {
      for (const char* key : {"rho", "abs_rho", "sign", "p_value", "ci_lower", "ci_upper"})
        out.back()[key] = nullptr;
    }
  }
  return out;
}

}  // namespace slamtune::method
