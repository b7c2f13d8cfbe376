#include "report/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/figure.hpp"
#include "report/convergence_line.hpp"

namespace slamtune::report {

namespace {

std::pair<std::size_t, std::size_t> grid_for(std::size_t panels) {
  const std::size_t cols = panels <= 1 ? 1 : (panels <= 4 ? 2 : 3);
  return {(panels + cols - 1) / cols, cols};
}

}  // namespace

void plot_test_intervals(const method::TestResult& test, const std::filesystem::path& file) {
  const std::size_t panels = std::max<std::size_t>(test.references.size(), 1);
  const auto [rows, cols] = grid_for(panels);
  plot::Figure figure(360.0 * static_cast<double>(cols), 300.0 * static_cast<double>(rows), rows,
                      cols);
  figure.set_title(fmt::format("{}: candidates against the default's CI", test.name));
  std::vector<std::string> names = {"default"};
  for (const auto& c : test.candidates) names.push_back(c.score.name);
  for (std::size_t s = 0; s < test.references.size(); ++s) {
    const auto& ref = test.references[s];
    auto& ax = figure.axes(s / cols, s % cols);
    ax.set_title(ref.sequence);
    ax.set_ylabel("ATE RMSE [m]");
    ax.set_categories(names);
    const double n = static_cast<double>(names.size());
    const std::vector<double> band_x = {-0.5, n - 0.5};
    const std::vector<double> band_lo = {ref.lower, ref.lower};
    const std::vector<double> band_hi = {ref.upper, ref.upper};
    ax.fill_between(band_x, band_lo, band_hi, plot::kGray.with_alpha(0.2), "default CI");
    const std::vector<double> x0 = {0.0}, m0 = {ref.mean}, lo0 = {ref.lower}, hi0 = {ref.upper};
    ax.error_bars(x0, lo0, hi0, {.color = plot::kBlack, .width = 1.5});
    ax.scatter(x0, m0, {.color = plot::kBlack, .size = 4.0});
    double ymin = ref.lower, ymax = ref.upper;
    for (std::size_t c = 0; c < test.candidates.size(); ++c) {
      const auto& m = test.candidates[c].score.measurements[s];
      const std::vector<double> x = {static_cast<double>(c + 1)};
      const auto verdict = test.candidates[c].score.verdicts[s];
      const plot::Color color =
          verdict == method::Verdict::optimal
              ? plot::palette(2)
              : (verdict == method::Verdict::under_performing ? plot::palette(3)
                                                              : plot::palette(0));
      if (m.failed()) {
        ax.text(x[0] - 0.2, ref.mean, "failed", plot::palette(3), 10.0);
        continue;
      }
      const std::vector<double> v = {m.value}, lo = {m.lower}, hi = {m.upper};
      if (m.kind == method::Measurement::Kind::interval) {
        ax.error_bars(x, lo, hi, {.color = color, .width = 1.5});
      }
      ax.scatter(x, v, {.color = color, .size = 4.0});
      ymin = std::min(ymin, m.lower);
      ymax = std::max(ymax, m.upper);
    }
    const double pad = std::max(0.1 * (ymax - ymin), 1e-3 * std::max(std::fabs(ymax), 1e-6));
    ax.set_ylim(std::max(0.0, ymin - pad), ymax + pad);
    ax.set_xlim(-0.5, n - 0.5);
  }
  figure.save(file);
}

void plot_convergence(const std::vector<method::TrainResult>& trains, std::size_t workers,
                      const std::filesystem::path& file) {
  plot::Figure figure(1000, 420, 1, 2);
  figure.set_title("Optimiser convergence (best full-fidelity objective so far)");
  auto& by_runs = figure.axes(0, 0);
  auto& by_time = figure.axes(0, 1);
  by_runs.set_xlabel("target runs");
  by_time.set_xlabel("run time [s] (sum of run wall times / workers)");
  by_runs.set_ylabel("objective");
  by_time.set_ylabel("objective");
  bool any = false;
  for (std::size_t t = 0; t < trains.size(); ++t) {
    const auto& train = trains[t];
    const auto line = convergence_line(train, workers);
    if (line.best.empty()) continue;
    any = true;
    const std::string label = fmt::format("{} ({})", train.name, train.optimizer);
    by_runs.line(line.runs, line.best, {.color = plot::palette(t), .width = 2.0}, label);
    by_time.line(line.seconds, line.best, {.color = plot::palette(t), .width = 2.0}, label);
  }
  if (any) {
    by_runs.legend();
    by_time.legend();
  } else {
    by_runs.text(0.0, 0.0, "no finished full-fidelity trial yet");
  }
  figure.save(file);
}

void plot_sensitivity(const method::SensitivityResult& sensitivity,
                      const std::filesystem::path& file) {
  const auto& inf = sensitivity.influences;
  plot::Figure figure(std::max(600.0, 90.0 * static_cast<double>(inf.size()) + 200.0), 420);
  auto& ax = figure.axes();
  ax.set_title(fmt::format("Spearman rho of value against mean ATE on {} (95% bootstrap CI)",
                           sensitivity.sequence));
  ax.set_ylabel("rho");
  std::vector<std::string> names;
  for (const auto& p : inf) {
    names.push_back(p.parameter == sensitivity.placebo ? p.parameter + " (placebo)" : p.parameter);
  }
  ax.set_categories(names);
  for (std::size_t i = 0; i < inf.size(); ++i) {
    const auto& p = inf[i];
    plot::Color color = plot::palette(0);
    if (p.parameter == sensitivity.placebo) {
      color = plot::kGray;
    } else if (!p.significant) {
      color = plot::palette(0).with_alpha(0.35);
    }
    const std::vector<double> x = {static_cast<double>(i)}, h = {p.test.rho};
    ax.bars(x, h, 0.6, color, i == 0 ? "rho (pale: not significant)" : "");
    const std::vector<double> lo = {p.interval.lower}, hi = {p.interval.upper};
    ax.error_bars(x, lo, hi, {.color = plot::kBlack, .width = 1.2});
  }
  ax.set_ylim(-1.05, 1.05);
  ax.set_xlim(-0.6, static_cast<double>(std::max<std::size_t>(inf.size(), 1)) - 0.4);
  ax.hline(0.0, {.color = plot::kBlack, .width = 0.8});
  figure.save(file);
}

void plot_sweeps(const method::SensitivityResult& sensitivity, const std::filesystem::path& file) {
  const std::size_t panels = std::max<std::size_t>(sensitivity.influences.size(), 1);
  const auto [rows, cols] = grid_for(panels);
  plot::Figure figure(360.0 * static_cast<double>(cols), 280.0 * static_cast<double>(rows), rows,
                      cols);
  figure.set_title(fmt::format("One-at-a-time sweeps on {}", sensitivity.sequence));
  for (std::size_t i = 0; i < sensitivity.influences.size(); ++i) {
    const auto& p = sensitivity.influences[i];
    auto& ax = figure.axes(i / cols, i % cols);
    ax.set_title(fmt::format("{} (rho {:.2f}, p {:.2g})", p.parameter, p.test.rho, p.test.p_value));
    ax.set_ylabel("mean ATE [m]");
    std::vector<double> xs, ys;
    for (const auto& v : p.points) {
      xs.push_back(v.value);
      ys.push_back(v.mean_ate);
    }
    ax.line(xs, ys, {.color = plot::palette(i), .width = 1.5});
    ax.scatter(xs, ys, {.color = plot::palette(i), .size = 3.0});
  }
  figure.save(file);
}

void plot_importance(const analysis::StepImportance& importance,
                     const method::SensitivityResult* sensitivity,
                     const std::filesystem::path& file) {
  // One parameter order for every panel: the ATE's main effects (or the failures'), largest
  // first.
  const auto& lead = importance.ate.decomposed() ? importance.ate : importance.failure;
  std::vector<std::string> order;
  for (const auto* e : analysis::largest_first(lead.main_effects)) order.push_back(e->parameter);
  if (order.empty()) order = importance.parameters;
  std::vector<const analysis::ParameterInfluence*> influences;
  bool any_swept = false;
  for (const auto& name : order) {
    const analysis::ParameterInfluence* found = nullptr;
    if (sensitivity) {
      for (const auto& p : sensitivity->influences) {
        if (p.parameter == name) found = &p;
      }
    }
    influences.push_back(found);
    any_swept = any_swept || found != nullptr;
  }
  struct SharePanel {
    const analysis::VarianceShares* shares;
    std::string title;
  };
  std::vector<SharePanel> share_panels;
  if (importance.ate.decomposed()) {
    share_panels.push_back({&importance.ate, "fANOVA: share of the variance of log ATE"});
  }
  if (importance.failure.decomposed()) {
    share_panels.push_back({&importance.failure, "fANOVA: share of the variance of failure"});
  }
  const std::size_t panels = std::max<std::size_t>((any_swept ? 1 : 0) + share_panels.size(), 1);
  plot::Figure figure(420.0 * static_cast<double>(panels) + 60.0, 480, 1, panels);
  figure.set_title(
      fmt::format("Importance in '{}': one at a time (Spearman) and over the trained "
                  "configs (fANOVA, std over trees)",
                  importance.step));
  std::size_t column = 0;
  if (any_swept) {
    auto& ax = figure.axes(0, column++);
    ax.set_title("Spearman |rho|, others at default");
    ax.set_ylabel("|rho| (pale: not significant)");
    ax.set_categories(order);
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (!influences[i]) continue;
      const std::vector<double> x = {static_cast<double>(i)};
      const std::vector<double> h = {std::abs(influences[i]->test.rho)};
      ax.bars(x, h, 0.6,
              influences[i]->significant ? plot::palette(0) : plot::palette(0).with_alpha(0.35));
    }
    ax.set_ylim(0.0, 1.05);
    ax.set_xlim(-0.6, static_cast<double>(order.size()) - 0.4);
  }
  for (const auto& panel : share_panels) {
    auto& ax = figure.axes(0, column++);
    ax.set_title(panel.title);
    ax.set_ylabel("fraction of the variance");
    std::vector<const analysis::EffectShare*> shown;
    for (const auto& name : order) {
      if (const auto* e = panel.shares->main_effect(name)) shown.push_back(e);
    }
    std::size_t pairs = 0;
    for (const auto* e : analysis::largest_first(panel.shares->interactions)) {
      if (pairs == 5 || e->fraction.mean < 0.01) break;
      shown.push_back(e);
      ++pairs;
    }
    std::vector<std::string> names;
    double top = 0.1;
    bool labelled_main = false, labelled_pair = false;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const auto& f = shown[i]->fraction;
      names.push_back(shown[i]->label());
      const bool pair = shown[i]->is_pair();
      const std::vector<double> x = {static_cast<double>(i)}, h = {f.mean};
      // One legend entry per kind of bar.
      std::string label;
      if (pair && !labelled_pair) label = "pair (interaction)";
      if (!pair && !labelled_main) label = "main effect";
      if (pair) {
        labelled_pair = true;
      } else {
        labelled_main = true;
      }
      ax.bars(x, h, 0.6, plot::palette(pair ? 1 : 0), label);
      const std::vector<double> lo = {std::max(0.0, f.mean - f.std)};
      const std::vector<double> hi = {std::min(1.0, f.mean + f.std)};
      ax.error_bars(x, lo, hi, {.color = plot::kBlack, .width = 1.2});
      top = std::max(top, hi[0]);
    }
    ax.set_categories(names);
    ax.set_ylim(0.0, std::min(1.0, top) * 1.15);
    ax.set_xlim(-0.6, static_cast<double>(std::max<std::size_t>(shown.size(), 1)) - 0.4);
    ax.legend();
  }
  if (column == 0) figure.axes().text(0.0, 0.0, "nothing was decomposed");
  figure.save(file);
}

void plot_ablation(const method::AblationResult& ablation, const std::filesystem::path& file) {
  plot::Figure figure(760, 420);
  auto& ax = figure.axes();
  ax.set_title(fmt::format("{}: mean ATE along the path from the default", ablation.name));
  ax.set_ylabel("mean ATE [m]");
  std::vector<std::string> names = {"default"};
  std::vector<double> xs = {0.0}, ys;
  if (ablation.path) {
    const auto& path = *ablation.path;
    ys.push_back(path.source_mean_ate);
    for (std::size_t i = 0; i < path.stages.size(); ++i) {
      const auto& stage = path.stages[i];
      names.push_back(fmt::format("+{}", stage.parameter));
      xs.push_back(static_cast<double>(i + 1));
      ys.push_back(stage.mean_ate);
    }
    ax.set_categories(names);
    ax.line(xs, ys, {.color = plot::kGray, .width = 1.0});
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const bool passenger = i > 0 && path.stages[i - 1].passenger;
      const std::vector<double> x = {xs[i]}, y = {ys[i]};
      ax.scatter(
          x, y,
          {.color = passenger ? plot::kGray : plot::palette(0), .size = passenger ? 3.5 : 5.0});
    }
  }
  ax.set_xlim(-0.5, static_cast<double>(names.size()) - 0.5);
  figure.save(file);
}

void plot_top_view(const traj::Trajectory& ground_truth,
                   const std::vector<TopViewSeries>& estimates, const std::string& title,
                   const std::filesystem::path& file) {
  plot::Figure figure(640, 560);
  auto& ax = figure.axes();
  ax.set_title(title);
  ax.set_xlabel("x [m]");
  ax.set_ylabel("z [m]");
  ax.set_equal_aspect(true);
  const auto xz = [](const traj::Trajectory& t, std::vector<double>& x, std::vector<double>& z) {
    for (const auto& p : t.positions) {
      x.push_back(p.x());
      z.push_back(p.z());
    }
  };
  std::vector<double> gx, gz;
  xz(ground_truth, gx, gz);
  ax.line(gx, gz, {.color = plot::kBlack, .width = 2.0, .dashed = true}, "ground truth");
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    std::vector<double> ex, ez;
    xz(estimates[i].trajectory, ex, ez);
    ax.line(ex, ez, {.color = plot::palette(i), .width = 1.5}, estimates[i].label);
  }
  ax.legend(plot::LegendCorner::top_left);
  figure.save(file);
}

}  // namespace slamtune::report
