#include "python/metric_calls.hpp"

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <future>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "python/json_to_python.hpp"
#include "python/metric_keywords.hpp"
#include "python/trajectory_arrays.hpp"
#include "traj/ape.hpp"
#include "traj/kitti_drift.hpp"
#include "traj/rpe.hpp"
#include "traj/trajectory_io.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

// Keywords of the files' reading (the CLI's --ref-format, --ref-times, ...).
const std::vector<std::string> kReadingKeywords{"ref_format", "est_format",
                                                "drop_duplicate_stamps"};
const std::vector<std::string> kTimesKeywords{"ref_times", "est_times"};
const std::vector<std::string> kEvaluationKeywords{"align", "n_to_align", "relation",
                                                   "assoc", "max_diff",   "offset"};
const std::vector<std::string> kRpeKeywords{"delta", "unit", "all_pairs"};

std::vector<std::string> joined(std::initializer_list<const std::vector<std::string>*> lists) {
  std::vector<std::string> all;
  for (const auto* list : lists) all.insert(all.end(), list->begin(), list->end());
  return all;
}

// Where one side of the pair comes from: a Trajectory object, or a file to read.
struct PairSide {
  SharedTrajectory trajectory;
  std::optional<std::filesystem::path> file;
  traj::ReadOptions reading;
};

PairSide pair_side(py::handle argument, const std::string& side, const MetricKeywords& keywords) {
  PairSide result;
  const std::string format_keyword = side + "_format", times_keyword = side + "_times";
  if (py::isinstance<traj::Trajectory>(argument)) {
    for (const auto& keyword : {format_keyword, times_keyword})
      if (keywords.given(keyword))
        throw InputError(keyword, 0,
                         fmt::format("applies to a file, but {} is a slamtune.Trajectory; leave "
                                     "it out",
                                     side));
    result.trajectory = argument.cast<SharedTrajectory>();
    return result;
  }
  if (!py::isinstance<py::str>(argument) && !py::hasattr(argument, "__fspath__"))
    throw InputError(
        side, 0,
        fmt::format("is a {}; give a slamtune.Trajectory or a trajectory file path",
                    std::string(py::str(py::type::handle_of(argument).attr("__name__")))));
  result.file = py::str(py::module_::import("os").attr("fspath")(argument)).cast<std::string>();
  if (const auto format = keywords.text(format_keyword))
    result.reading.format = traj::parse_format(*format, format_keyword);
  result.reading.times = keywords.path(times_keyword);
  result.reading.drop_duplicate_stamps = keywords.flag("drop_duplicate_stamps").value_or(false);
  // The matrices as written, for evo's arithmetic on rotations (as `slamtune rpe` reads them).
  result.reading.keep_file_rotations = true;
  return result;
}

// Both sides as trajectories; files are read in parallel, without the GIL. Warnings (duplicated
// stamps) become Python warnings once the GIL is back.
std::pair<SharedTrajectory, SharedTrajectory> resolve_pair(py::handle ref, py::handle est,
                                                           const MetricKeywords& keywords) {
  PairSide r = pair_side(ref, "ref", keywords);
  PairSide e = pair_side(est, "est", keywords);
  if (keywords.given("drop_duplicate_stamps") && !r.file && !e.file)
    throw InputError("drop_duplicate_stamps", 0,
                     "applies to files, but ref and est are slamtune.Trajectory objects; leave "
                     "it out");
  std::vector<std::string> warnings;
  std::mutex warnings_mutex;
  const auto collect = [&](const std::string& message) {
    std::lock_guard lock(warnings_mutex);
    warnings.push_back(message);
  };
  r.reading.warn = collect;
  e.reading.warn = collect;
  {
    py::gil_scoped_release release;
    std::future<traj::Trajectory> est_read;
    if (e.file)
      est_read =
          std::async(std::launch::async, [&] { return traj::read_trajectory(*e.file, e.reading); });
    if (r.file)
      r.trajectory = std::make_shared<traj::Trajectory>(traj::read_trajectory(*r.file, r.reading));
    if (e.file) e.trajectory = std::make_shared<traj::Trajectory>(est_read.get());
  }
  if (!warnings.empty()) {
    py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& message : warnings) warn(message, py::arg("stacklevel") = 2);
  }
  return {r.trajectory, e.trajectory};
}

traj::AssociationOptions association_options(const MetricKeywords& keywords) {
  traj::AssociationOptions association;
  if (const auto method = keywords.text("assoc"))
    association.method = traj::parse_association_method(*method, "assoc");
  if (const auto max_diff = keywords.number("max_diff")) {
    if (*max_diff < 0)
      throw InputError("max_diff", 0,
                       fmt::format("is {}; give 0 or more seconds (or leave it out for the "
                                   "method's default)",
                                   *max_diff));
    association.max_diff = *max_diff;
  }
  association.offset = keywords.number("offset").value_or(0.0);
  return association;
}

// A metric's outcome with the estimate it was computed on, for the aligned estimate.
template <class Result>
struct Outcome {
  Result result;
  SharedTrajectory estimate;
  SharedTrajectory aligned;      // made on first access
  traj::RpeOptions rpe_options;  // RPE only (its JSON names delta, unit, pairs)
};
using ApeOutcome = Outcome<traj::ApeResult>;
using RpeOutcome = Outcome<traj::RpeResult>;

// The estimate with the alignment applied to every pose (a copy, made once).
template <class O>
SharedTrajectory aligned_estimate(O& outcome) {
  if (!outcome.aligned) {
    auto aligned = std::make_shared<traj::Trajectory>(*outcome.estimate);
    {
      py::gil_scoped_release release;
      traj::apply_alignment(*aligned, outcome.result.alignment);
    }
    outcome.aligned = std::move(aligned);
  }
  return outcome.aligned;
}

py::array errors_view(const std::vector<double>& errors, py::handle owner) {
  py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(errors.size())},
                 {static_cast<py::ssize_t>(sizeof(double))}, errors.data(), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// Statistics, alignment, errors and the aligned estimate: what APE and RPE results share.
template <class O>
void bind_error_result(py::class_<O, std::shared_ptr<O>>& cls) {
  cls.def_property_readonly(
         "n", [](const O& o) { return o.result.n; }, "pose pairs compared")
      .def_property_readonly("rmse", [](const O& o) { return o.result.stats.rmse; })
      .def_property_readonly("mean", [](const O& o) { return o.result.stats.mean; })
      .def_property_readonly("median", [](const O& o) { return o.result.stats.median; })
      .def_property_readonly(
          "std", [](const O& o) { return o.result.stats.std; },
          "population standard deviation (ddof 0), as evo")
      .def_property_readonly("min", [](const O& o) { return o.result.stats.min; })
      .def_property_readonly("max", [](const O& o) { return o.result.stats.max; })
      .def_property_readonly("sse", [](const O& o) { return o.result.stats.sse; })
      .def_property_readonly(
          "scale", [](const O& o) { return o.result.alignment.scale; },
          "the alignment's scale (1 unless sim3 or scale)")
      .def_property_readonly(
          "alignment_type",
          [](const O& o) { return std::string(traj::to_string(o.result.alignment.type)); })
      .def_property_readonly(
          "alignment", [](const O& o) { return Eigen::Matrix4d(o.result.alignment.matrix()); },
          "4 x 4 [[s R, t], [0 0 0 1]] taking the estimate onto the reference")
      .def_property_readonly(
          "errors",
          [](py::object self) { return errors_view(self.cast<const O&>().result.errors, self); },
          "per pair, in association order (a read-only view)")
      .def_property_readonly(
          "aligned", [](O& o) { return aligned_estimate(o); },
          "the whole estimate with the alignment applied to every pose")
      .def_property_readonly(
          "stats", [](const O& o) { return to_python(traj::to_json(o.result.stats)); },
          "rmse, mean, median, std, min, max, sse as a dict");
}

std::shared_ptr<ApeOutcome> call_ape(py::handle ref, py::handle est, const py::kwargs& kwargs) {
  const MetricKeywords keywords("ape", kwargs,
                                joined({&kReadingKeywords, &kTimesKeywords, &kEvaluationKeywords}));
  traj::ApeOptions options;
  if (const auto align = keywords.text("align"))
    options.alignment = traj::parse_alignment(*align, "align");
  options.n_to_align = keywords.count("n_to_align", 1).value_or(0);
  if (const auto relation = keywords.text("relation"))
    options.relation = traj::parse_pose_relation(*relation, "relation");
  options.association = association_options(keywords);
  options.keep_errors = true;
  auto [r, e] = resolve_pair(ref, est, keywords);
  auto outcome = std::make_shared<ApeOutcome>();
  outcome->estimate = e;
  py::gil_scoped_release release;
  outcome->result = traj::evaluate_ape(*r, *e, options);
  return outcome;
}

std::shared_ptr<RpeOutcome> call_rpe(py::handle ref, py::handle est, const py::kwargs& kwargs) {
  const MetricKeywords keywords(
      "rpe", kwargs,
      joined({&kReadingKeywords, &kTimesKeywords, &kEvaluationKeywords, &kRpeKeywords}));
  traj::RpeOptions options;
  if (const auto delta = keywords.number("delta")) options.delta = *delta;
  if (const auto unit = keywords.text("unit")) options.unit = traj::parse_delta_unit(*unit, "unit");
  options.all_pairs = keywords.flag("all_pairs").value_or(false);
  if (const auto relation = keywords.text("relation"))
    options.relation = traj::parse_pose_relation(*relation, "relation");
  if (const auto align = keywords.text("align"))
    options.alignment = traj::parse_alignment(*align, "align");
  options.n_to_align = keywords.count("n_to_align", 1).value_or(0);
  options.association = association_options(keywords);
  options.keep_errors = true;
  auto [r, e] = resolve_pair(ref, est, keywords);
  auto outcome = std::make_shared<RpeOutcome>();
  outcome->estimate = e;
  outcome->rpe_options = options;
  py::gil_scoped_release release;
  outcome->result = traj::evaluate_rpe(*r, *e, options);
  return outcome;
}

std::shared_ptr<traj::DriftResult> call_drift(py::handle ref, py::handle est,
                                              const py::kwargs& kwargs) {
  const MetricKeywords keywords("drift", kwargs, kReadingKeywords);
  auto [r, e] = resolve_pair(ref, est, keywords);
  py::gil_scoped_release release;
  return std::make_shared<traj::DriftResult>(traj::evaluate_kitti_drift(*r, *e));
}

}  // namespace

void bind_metric_calls(py::module_& module) {
  py::class_<ApeOutcome, std::shared_ptr<ApeOutcome>> ape_result(
      module, "ApeResult", "Absolute pose error: statistics, per-pose errors, the alignment.");
  bind_error_result(ape_result);
  ape_result.def(
      "to_dict", [](const ApeOutcome& o) { return to_python(traj::to_json(o.result)); },
      "the object `slamtune ape --json` prints");
  ape_result.def("__repr__", [](const ApeOutcome& o) {
    return fmt::format("<slamtune.ApeResult n={} rmse={:.6f} alignment={}>", o.result.n,
                       o.result.stats.rmse, traj::to_string(o.result.alignment.type));
  });

  py::class_<RpeOutcome, std::shared_ptr<RpeOutcome>> rpe_result(
      module, "RpeResult", "Relative pose error: statistics, per-pair errors, the pairs.");
  bind_error_result(rpe_result);
  rpe_result.def_property_readonly(
      "pairs",
      [](const RpeOutcome& o) {
        py::array_t<std::uint64_t> pairs(
            {static_cast<py::ssize_t>(o.result.pairs.size()), py::ssize_t{2}});
        auto out = pairs.mutable_unchecked<2>();
        for (std::size_t k = 0; k < o.result.pairs.size(); ++k) {
          out(static_cast<py::ssize_t>(k), 0) = o.result.pairs[k].first;
          out(static_cast<py::ssize_t>(k), 1) = o.result.pairs[k].second;
        }
        return pairs;
      },
      "K x 2 indices into the association (pair k compares association entries i and j)");
  rpe_result.def(
      "to_dict",
      [](const RpeOutcome& o) { return to_python(traj::to_json(o.result, o.rpe_options)); },
      "the object `slamtune rpe --json` prints");
  rpe_result.def("__repr__", [](const RpeOutcome& o) {
    return fmt::format("<slamtune.RpeResult n={} rmse={:.6f} delta={} {}>", o.result.n,
                       o.result.stats.rmse, o.rpe_options.delta,
                       traj::to_string(o.rpe_options.unit));
  });

  py::class_<traj::DriftResult, std::shared_ptr<traj::DriftResult>>(
      module, "DriftResult", "KITTI odometry devkit drift over 100..800 m segments.")
      .def_readonly("t_err_percent", &traj::DriftResult::t_err_percent)
      .def_readonly("r_err_deg_per_100m", &traj::DriftResult::r_err_deg_per_100m)
      .def_readonly("segments", &traj::DriftResult::segments)
      .def_property_readonly(
          "per_length",
          [](const traj::DriftResult& d) { return to_python(traj::to_json(d)["per_length"]); },
          "list of {length, segments, t_err_percent, r_err_deg_per_100m}")
      .def(
          "to_dict", [](const traj::DriftResult& d) { return to_python(traj::to_json(d)); },
          "the object `slamtune drift --json` prints")
      .def("__repr__", [](const traj::DriftResult& d) {
        return fmt::format(
            "<slamtune.DriftResult segments={} t_err={:.4f} % r_err={:.4f} "
            "deg/100m>",
            d.segments, d.t_err_percent, d.r_err_deg_per_100m);
      });

  module.def("ape", &call_ape, py::arg("ref"), py::arg("est"),
             R"(Absolute pose error of `est` against `ref` (slamtune.Trajectory or file paths).

Keywords (the CLI's options): align ("none", "se3", "sim3", "scale", "origin"), n_to_align,
relation ("trans", "angle_deg"), assoc ("evo", "tum"), max_diff, offset, ref_format, est_format,
ref_times, est_times, drop_duplicate_stamps. Returns an ApeResult.)");
  module.def("rpe", &call_rpe, py::arg("ref"), py::arg("est"),
             R"(Relative pose error of `est` against `ref` (slamtune.Trajectory or file paths).

Keywords: delta, unit ("frames", "meters"), all_pairs, and those of ape. Returns an RpeResult.)");
  module.def("drift", &call_drift, py::arg("ref"), py::arg("est"),
             R"(KITTI odometry devkit drift of `est` against `ref`, poses matched by index.

Keywords: ref_format, est_format, drop_duplicate_stamps. Returns a DriftResult.)");
}

}  // namespace slamtune::python
