#include "report/pareto_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.hpp"
#include "method/non_dominated_selection.hpp"
#include "method/recommendation.hpp"
#include "plot/figure.hpp"

namespace slamtune::report {
namespace {

// a no worse in both, better in one (both minimised).
bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  return a[0] <= b[0] && a[1] <= b[1] && (a[0] < b[0] || a[1] < b[1]);
}

}  // namespace

ParetoStage training_stage(const method::TrainResult& train) {
  ParetoStage stage;
  stage.name = train.name;
  for (const auto& t : train.trials) {
    if (!t.finished || !t.full_fidelity() || t.confirms || !t.objective || !t.cpu_seconds_per_frame)
      continue;
    stage.points.push_back({config_key(t.config), *t.objective, *t.cpu_seconds_per_frame});
  }
  return stage;
}

std::vector<ParetoPoint> pareto_front_of(const std::vector<ParetoPoint>& points) {
  std::vector<std::vector<double>> values;
  for (const auto& p : points) values.push_back({p.accuracy, p.cost});
  std::vector<ParetoPoint> front;
  for (const std::size_t i : method::non_dominated(values)) front.push_back(points[i]);
  std::stable_sort(front.begin(), front.end(), [](const ParetoPoint& a, const ParetoPoint& b) {
    return a.accuracy != b.accuracy ? a.accuracy < b.accuracy : a.cost < b.cost;
  });
  return front;
}

void plot_pareto(const std::vector<ParetoStage>& stages,
                 const std::optional<ParetoPoint>& default_point,
                 const std::optional<ParetoPoint>& recommended, const std::string& accuracy_label,
                 const std::string& cost_label, const std::filesystem::path& file) {
  plot::Figure figure(720, 540);
  auto& axes = figure.axes();
  axes.set_title("Accuracy against cost: every stage's configs and its front");
  axes.set_xlabel(accuracy_label);
  axes.set_ylabel(cost_label);
  axes.set_grid(true);
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const auto color = plot::palette(s);
    std::vector<double> xs, ys;
    for (const auto& p : stages[s].points) {
      xs.push_back(p.accuracy);
      ys.push_back(p.cost);
    }
    axes.scatter(xs, ys, {.color = color.with_alpha(0.45), .size = 2.5}, stages[s].name);
    // The front as a staircase: from each point right to the next one's accuracy, then down.
    const auto front = pareto_front_of(stages[s].points);
    std::vector<double> fx, fy;
    for (std::size_t i = 0; i < front.size(); ++i) {
      fx.push_back(front[i].accuracy);
      fy.push_back(front[i].cost);
      if (i + 1 < front.size()) {
        fx.push_back(front[i + 1].accuracy);
        fy.push_back(front[i].cost);
      }
    }
    if (fx.size() >= 2)
      axes.line(fx, fy, {.color = color, .width = 1.5}, stages[s].name + " front");
  }
  if (default_point) {
    const double x[] = {default_point->accuracy};
    const double y[] = {default_point->cost};
    axes.scatter(x, y, {.color = plot::kBlack, .size = 6.0}, "default");
  }
  if (recommended) {
    const double x[] = {recommended->accuracy};
    const double y[] = {recommended->cost};
    axes.scatter(x, y, {.color = plot::palette(3), .size = 8.0}, "recommended");
  }
  axes.legend(plot::LegendCorner::top_right);
  figure.save(file);
}

HypervolumeCurve hypervolume_curve(std::string optimizer, const std::vector<double>& runs,
                                   const std::vector<std::optional<ParetoPoint>>& trials,
                                   const ParetoPoint& reference) {
  HypervolumeCurve curve;
  curve.optimizer = std::move(optimizer);
  const std::vector<double> ref = {reference.accuracy, reference.cost};
  std::vector<std::vector<double>> front;  // non-dominated so far: the hypervolume is theirs
  for (std::size_t i = 0; i < trials.size() && i < runs.size(); ++i) {
    if (trials[i]) {
      const std::vector<double> p = {trials[i]->accuracy, trials[i]->cost};
      bool dominated = false;
      for (const auto& q : front) dominated = dominated || dominates(q, p) || q == p;
      if (!dominated) {
        std::erase_if(front, [&](const std::vector<double>& q) { return dominates(p, q); });
        front.push_back(p);
      }
    }
    curve.runs.push_back(runs[i]);
    curve.hypervolume.push_back(method::dominated_hypervolume(front, ref));
  }
  return curve;
}

void plot_hypervolume(const std::vector<HypervolumeCurve>& curves,
                      const std::filesystem::path& file) {
  plot::Figure figure(720, 480);
  auto& axes = figure.axes();
  axes.set_title("Hypervolume of the training front against runs");
  axes.set_xlabel("target runs");
  axes.set_ylabel("hypervolume");
  axes.set_grid(true);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    axes.line(curves[c].runs, curves[c].hypervolume, {.color = plot::palette(c), .width = 1.8},
              curves[c].optimizer);
  }
  axes.legend(plot::LegendCorner::bottom_right);
  figure.save(file);
}

Table non_dominated_table(const ParetoStage& stage, const std::optional<ParetoPoint>& default_point,
                          const std::string& accuracy_name, const std::string& cost_name) {
  Table table;
  table.name = "pareto_" + stage.name;
  table.title = fmt::format("The non-dominated configs of {}, most accurate first", stage.name);
  table.columns = {"config", accuracy_name, cost_name};
  if (default_point) table.columns.insert(table.columns.end(), {"error_ratio", "speedup"});
  for (const auto& p : pareto_front_of(stage.points)) {
    std::vector<Cell> row = {p.config, p.accuracy, p.cost};
    if (default_point) {
      // Ratios only where they are defined; an empty cell otherwise.
      row.resize(5);
      if (default_point->accuracy > 0.0) row[3] = p.accuracy / default_point->accuracy;
      if (p.cost > 0.0) row[4] = default_point->cost / p.cost;
    }
    table.add_row(std::move(row));
  }
  return table;
}

namespace {

// The validation and test stages of the held-out plane, in ratios to the default's.
void add_held_out_plane(const studyfile::StudyFile& file, const method::StudyResults& results,
                        const FigureFiles& files, Section& s) {
  const method::ValidationResult* validation = nullptr;
  for (const auto& v : results.validations) {
    if (v.trade_off) validation = &v;
  }
  if (!validation) return;
  ParetoStage raced{"validation", {}};
  for (std::size_t i = 0; i < validation->candidates.size(); ++i) {
    const auto& c = validation->trade_off->candidates[i];
    if (!c.speedup || c.sequence_log_ratios.empty()) continue;
    raced.points.push_back({validation->candidates[i].config.key, std::exp(-c.mean_log_ratio),
                            1.0 / c.speedup->speedup});
  }
  ParetoStage tested{"test", {}};
  std::optional<ParetoPoint> recommended;
  try {
    const auto rec = method::recommend(file, results);
    if (rec.trade_off && rec.candidate) {
      double log_sum = 0.0;
      for (const auto& t : rec.trade_off->sequences) {
        log_sum += std::log(t.error_ratio);
        if (t.speedup)
          tested.points.push_back({t.sequence, t.error_ratio, 1.0 / t.speedup->speedup});
      }
      if (rec.use_config && rec.trade_off->speedup && !rec.trade_off->sequences.empty()) {
        recommended =
            ParetoPoint{rec.candidate->key,
                        std::exp(log_sum / static_cast<double>(rec.trade_off->sequences.size())),
                        1.0 / rec.trade_off->speedup->speedup};
      }
    }
  } catch (const InputError&) {
    // The race has not finished: the validation points so far are drawn alone.
  }
  if (raced.points.empty()) return;
  std::vector<ParetoStage> stages = {raced};
  if (!tested.points.empty()) stages.push_back(tested);
  s.paragraphs.push_back(fmt::format(
      "Held out: each raced candidate's ATE ratio to the default's against its cost ratio on the "
      "validation sequences (geometric means over them), and the recommended config's on each "
      "test sequence; the default is at (1, 1), and a config below 1 + margin ({:g}) and left "
      "of 1 is as accurate, but faster.",
      1.0 + validation->trade_off->margin));
  s.figures.push_back(
      draw_figure(files, "pareto-held-out", "ATE ratio against cost ratio to the default, held out",
                  [&](const auto& f) {
                    plot_pareto(stages, ParetoPoint{"default", 1.0, 1.0}, recommended,
                                "ATE / default's ATE", "cost per frame / default's", f);
                  }));
}

}  // namespace

std::optional<Section> accuracy_speed_section(const studyfile::StudyFile& file,
                                              const method::StudyResults& results,
                                              const FigureFiles& files) {
  const auto& trains = results.trains;
  std::vector<ParetoStage> stages;
  std::vector<const method::TrainResult*> of;
  ParetoPoint worst{"", 0.0, 0.0};
  for (const auto& train : trains) {
    auto stage = training_stage(train);
    if (stage.points.empty()) continue;
    for (const auto& p : stage.points) {
      worst.accuracy = std::max(worst.accuracy, p.accuracy);
      worst.cost = std::max(worst.cost, p.cost);
    }
    stages.push_back(std::move(stage));
    of.push_back(&train);
  }
  if (stages.empty()) return std::nullopt;
  Section s{"Accuracy and speed", {}, {}, {}};
  s.paragraphs.push_back(
      "Every finished training trial's objective (lower is more accurate) against its CPU "
      "seconds per frame, and each step's front: the trials no other beats in both.");
  s.figures.push_back(draw_figure(files, "pareto",
                                  "Training objective against CPU seconds per "
                                  "frame, with each step's front",
                                  [&](const auto& f) {
                                    plot_pareto(stages, std::nullopt, std::nullopt,
                                                "training objective", "CPU seconds per frame", f);
                                  }));
  const ParetoPoint reference{"", 1.1 * worst.accuracy, 1.1 * worst.cost};
  std::vector<HypervolumeCurve> curves;
  for (const auto* train : of) {
    std::vector<double> runs;
    std::vector<std::optional<ParetoPoint>> points;
    double spent = 0.0;
    for (const auto& t : train->trials) {
      spent += static_cast<double>(t.runs);
      runs.push_back(spent);
      if (t.finished && t.full_fidelity() && !t.confirms && t.objective &&
          t.cpu_seconds_per_frame) {
        points.push_back(ParetoPoint{"", *t.objective, *t.cpu_seconds_per_frame});
      } else {
        points.push_back(std::nullopt);
      }
    }
    curves.push_back(hypervolume_curve(fmt::format("{} ({})", train->name, train->optimizer), runs,
                                       points, reference));
  }
  s.figures.push_back(draw_figure(files, "hypervolume",
                                  "Hypervolume of each step's front against its runs",
                                  [&](const auto& f) { plot_hypervolume(curves, f); }));
  for (const auto& stage : stages) {
    s.tables.push_back(
        non_dominated_table(stage, std::nullopt, "training_objective", "cpu_seconds_per_frame"));
  }
  add_held_out_plane(file, results, files, s);
  return s;
}

}  // namespace slamtune::report
