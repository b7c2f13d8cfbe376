#include "vo/parameters.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune::vo {
namespace {

using S = Settings;

ParamSpec integer(std::string name, int S::*field, double min, double max, std::string text) {
  return {std::move(name), ParamType::integer, min, max, {}, std::move(text), field};
}
ParamSpec real(std::string name, double S::*field, double min, double max, std::string text) {
  return {std::move(name), ParamType::real, min, max, {}, std::move(text), field};
}
ParamSpec boolean(std::string name, bool S::*field, std::string text) {
  return {std::move(name), ParamType::boolean, 0, 1, {}, std::move(text), field};
}
ParamSpec categorical(std::string name, std::string S::*field, std::vector<std::string> choices,
                      std::string text) {
  return {std::move(name),    ParamType::categorical, 0,    0,
          std::move(choices), std::move(text),        field};
}

std::vector<ParamSpec> make_specs() {
  return {
      integer("ORBextractor.nFeatures", &S::n_features, 100, 8000,
              "ORB features extracted from the left image (all pyramid levels together)"),
      real("ORBextractor.scaleFactor", &S::scale_factor, 1.05, 2.0,
           "scale between consecutive levels of the image pyramid"),
      integer("ORBextractor.nLevels", &S::n_levels, 1, 12, "number of pyramid levels"),
      integer("ORBextractor.iniThFAST", &S::ini_th_fast, 1, 100,
              "FAST threshold tried first in every grid cell"),
      integer("ORBextractor.minThFAST", &S::min_th_fast, 1, 100,
              "lower FAST threshold used in a cell that has no corner above iniThFAST"),
      integer("ORBextractor.cellSize", &S::cell_size, 8, 128,
              "side (px) of the grid cells that spread FAST corners over the image"),
      integer("ORBextractor.edgeThreshold", &S::edge_threshold, 19, 64,
              "image border (px) without features; must hold the rotated descriptor patch"),
      real("ORBextractor.blurSigma", &S::blur_sigma, 0.5, 4.0,
           "Gaussian blur sigma (px) applied before computing descriptors"),
      real("ORBextractor.rightFeatureRatio", &S::right_features, 0.25, 2.0,
           "features extracted from the right image, as a fraction of nFeatures"),

      real("ThDepth", &S::th_depth, 5.0, 200.0,
           "close/far point threshold in baselines: close points are trusted for new map points"),
      real("Stereo.minDepth", &S::min_depth, 0.1, 20.0,
           "smallest depth (m) searched by stereo matching (sets the largest disparity)"),
      real("Stereo.minDisparity", &S::min_disparity, 0.01, 20.0,
           "smallest disparity (px) accepted as a stereo measurement"),
      real("Stereo.rowTolerance", &S::row_tolerance, 0.5, 8.0,
           "rows (px, times the level scale) a right keypoint may be off the left one's row"),
      integer("Stereo.TH_ORB", &S::stereo_th_orb, 10, 200,
              "largest descriptor distance of a left-right stereo match"),
      integer("Stereo.sadWindow", &S::sad_window, 1, 10,
              "half size (px) of the SAD patch that refines a stereo match"),
      integer("Stereo.sadSearch", &S::sad_search, 1, 10,
              "half range (px at the keypoint's level) of the SAD refinement search"),
      real("Stereo.sadOutlierFactor", &S::sad_outlier_factor, 1.0, 10.0,
           "stereo matches with SAD above this times the median SAD are dropped"),

      integer("Matcher.TH_HIGH", &S::th_high, 10, 256,
              "largest descriptor distance of a projection match"),
      integer("Matcher.TH_LOW", &S::th_low, 10, 256,
              "largest descriptor distance of a relocalisation (PnP) match"),
      real("Matcher.ratioMotion", &S::ratio_motion, 0.5, 1.0,
           "best/second-best distance ratio in motion-model matching"),
      real("Matcher.ratioLocalMap", &S::ratio_local_map, 0.5, 1.0,
           "best/second-best distance ratio in local-map matching"),
      real("Matcher.ratioRelocalisation", &S::ratio_relocalisation, 0.5, 1.0,
           "best/second-best distance ratio in relocalisation matching"),
      boolean("Matcher.checkOrientation", &S::check_orientation,
              "keep only matches whose orientation change agrees with the dominant ones"),
      integer("Matcher.histoLength", &S::histo_length, 4, 90,
              "bins of the rotation-consistency histogram"),

      boolean("Tracking.useMotionModel", &S::use_motion_model,
              "predict the pose with a constant-velocity model (else: last pose)"),
      real("Tracking.motionWindow", &S::motion_window, 1.0, 50.0,
           "search radius (px, times level scale) for motion-model projection matching"),
      real("Tracking.motionRetryFactor", &S::motion_retry_factor, 1.0, 5.0,
           "window growth for the second motion-model search when matches are few"),
      integer("Tracking.minMotionMatches", &S::min_motion_matches, 5, 300,
              "motion-model matches needed before falling back to PnP-RANSAC"),
      real("Tracking.localMapWindow", &S::local_map_window, 0.5, 20.0,
           "search radius (px, times level scale) for local-map projection matching"),
      integer("Tracking.minInliers", &S::min_inliers, 5, 300,
              "pose inliers after local-map tracking for a frame to count as tracked"),
      integer("Tracking.minInliersAfterRelocalisation", &S::min_inliers_relocalised, 5, 300,
              "pose inliers needed in the frame right after a relocalisation"),
      integer("Tracking.maxLostFrames", &S::max_lost_frames, 1, 1000,
              "consecutive untracked frames after which tracking is lost beyond recovery"),
      real("Tracking.viewingCosLimit", &S::max_view_angle_cos, 0.0, 1.0,
           "map points seen at a viewing-angle cosine below this are not searched"),
      boolean("Tracking.ransacEveryFrame", &S::ransac_every_frame,
              "screen motion-model matches with PnP-RANSAC before the pose optimisation"),

      integer("PoseOptimization.rounds", &S::pose_rounds, 1, 10,
              "optimise-then-reclassify-outliers rounds of the pose-only optimisation"),
      integer("PoseOptimization.iterations", &S::pose_iterations, 1, 100,
              "solver iterations per pose-optimisation round"),
      real("PoseOptimization.chi2Mono", &S::chi2_mono, 0.5, 50.0,
           "chi-square gate (2 dof) of a monocular observation; its square root is the kernel "
           "width"),
      real("PoseOptimization.chi2Stereo", &S::chi2_stereo, 0.5, 50.0,
           "chi-square gate (3 dof) of a stereo observation; its square root is the kernel width"),
      categorical("PoseOptimization.robustKernel", &S::robust_kernel, {"huber", "cauchy"},
                  "robust loss of the pose-only optimisation"),

      integer("PnP.ransacIterations", &S::ransac_iterations, 10, 5000,
              "largest number of PnP-RANSAC hypotheses (seeded by --seed)"),
      real("PnP.reprojectionThreshold", &S::ransac_threshold, 0.5, 20.0,
           "reprojection error (px at level 0, times level scale) of a RANSAC inlier"),
      integer("PnP.minInliers", &S::pnp_min_inliers, 4, 500,
              "RANSAC inliers needed to accept a relocalisation"),
      real("PnP.confidence", &S::ransac_confidence, 0.5, 0.9999,
           "probability of an all-inlier sample at which RANSAC stops early"),

      real("KeyFrame.minTrackedRatio", &S::kf_tracked_ratio, 0.1, 1.0,
           "new keyframe when tracked points fall below this fraction of the reference keyframe's"),
      integer("KeyFrame.maxFrames", &S::kf_max_frames, 1, 100,
              "a keyframe is inserted at least every this many frames"),
      integer("KeyFrame.minFrames", &S::kf_min_frames, 0, 50,
              "no keyframe within this many frames of the last one (unless tracking is weak)"),
      integer("KeyFrame.closeTrackedMin", &S::kf_close_tracked, 0, 1000,
              "new keyframe when fewer close points than this are tracked ..."),
      integer("KeyFrame.closeUntrackedMin", &S::kf_close_untracked, 0, 1000,
              "... and more close stereo points than this could be added"),
      integer("KeyFrame.minNewPoints", &S::kf_min_new_points, 0, 2000,
              "a new keyframe creates at least this many points (closest first, far ones too)"),
      real("KeyFrame.redundantRatio", &S::kf_redundant_ratio, 0.5, 1.0,
           "a keyframe is culled when this fraction of its points is seen by enough others"),
      integer("KeyFrame.redundantObservers", &S::kf_redundant_observers, 1, 10,
              "other keyframes that must see a point for it to count as redundant"),

      integer("LocalMap.maxKeyFrames", &S::local_map_keyframes, 2, 200,
              "keyframes whose points form the local map tracked in each frame"),
      boolean("LocalBA.enabled", &S::local_ba, "run local bundle adjustment at every new keyframe"),
      integer("LocalBA.windowSize", &S::ba_window, 1, 50,
              "keyframes optimised by local BA (the new one and its best covisible ones)"),
      integer("LocalBA.iterations", &S::ba_iterations, 1, 100,
              "solver iterations of local BA before outlier removal"),
      integer("LocalBA.refineIterations", &S::ba_refine_iterations, 0, 100,
              "solver iterations of local BA after outlier removal"),
      real("LocalBA.functionTolerance", &S::ba_function_tolerance, 0.0, 0.1,
           "local BA stops when an iteration lowers the cost by less than this fraction"),
      categorical("LocalBA.robustKernel", &S::ba_kernel, {"huber", "cauchy"},
                  "robust loss of local bundle adjustment"),

      integer("MapPoint.minObservations", &S::mp_min_observations, 1, 10,
              "a map point seen by fewer keyframes than this after cullAge keyframes is culled"),
      real("MapPoint.minFoundRatio", &S::mp_min_found_ratio, 0.0, 1.0,
           "a map point found in fewer than this fraction of the frames predicting it is culled"),
      integer("MapPoint.cullAge", &S::mp_cull_age, 1, 20,
              "keyframes after its creation at which a map point's observations are checked"),
      integer("Map.maxKeyFrames", &S::map_max_keyframes, 10, 100000,
              "keyframes kept in memory; older ones (and points only they see) are dropped"),

      integer("Initialization.minKeyPoints", &S::init_min_keypoints, 10, 5000,
              "left keypoints needed to (re)initialise the map from one stereo frame"),
      integer("Initialization.minStereoPoints", &S::init_min_stereo, 10, 5000,
              "stereo-matched keypoints needed to (re)initialise the map"),

      real("Debug.placebo", &S::placebo, 0.0, 1.0,
           "ignored on purpose: a control that sensitivity analysis must find not significant"),
  };
}

bool is_integral(double x) {
  return std::floor(x) == x;
}

std::string range_text(const ParamSpec& spec) {
  switch (spec.type) {
    case ParamType::integer:
      return fmt::format("integer in [{}, {}]", static_cast<long long>(spec.min),
                         static_cast<long long>(spec.max));
    case ParamType::real:
      return fmt::format("number in [{}, {}]", spec.min, spec.max);
    case ParamType::boolean:
      return "true or false";
    case ParamType::categorical:
      return fmt::format("one of {}", fmt::join(spec.choices, ", "));
  }
  return "";
}

}  // namespace

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::integer:
      return "int";
    case ParamType::real:
      return "float";
    case ParamType::boolean:
      return "bool";
    case ParamType::categorical:
      return "categorical";
  }
  return "";
}

const std::vector<ParamSpec>& parameter_specs() {
  static const std::vector<ParamSpec> specs = make_specs();
  return specs;
}

const ParamSpec* find_parameter(std::string_view name) {
  for (const auto& spec : parameter_specs())
    if (spec.name == name) return &spec;
  return nullptr;
}

std::string value_text(const Settings& settings, const ParamSpec& spec) {
  return std::visit(
      [&](auto field) -> std::string {
        const auto& value = settings.*field;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, bool>)
          return value ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return value;
        else
          return fmt::format("{}", value);
      },
      spec.field);
}

nlohmann::json parameters_json() {
  const Settings defaults;
  auto list = nlohmann::json::array();
  for (const auto& spec : parameter_specs()) {
    nlohmann::json p;
    p["name"] = spec.name;
    p["type"] = std::string(to_string(spec.type));
    std::visit([&](auto field) { p["default"] = defaults.*field; }, spec.field);
    switch (spec.type) {
      case ParamType::integer:
        p["min"] = static_cast<long long>(spec.min);
        p["max"] = static_cast<long long>(spec.max);
        break;
      case ParamType::real:
        p["min"] = spec.min;
        p["max"] = spec.max;
        break;
      case ParamType::boolean:
        break;  // no numeric bounds: a bool's range is its two values
      case ParamType::categorical:
        p["choices"] = spec.choices;
        break;
    }
    p["description"] = spec.description;
    list.push_back(std::move(p));
  }
  return nlohmann::json{{"parameters", list}};
}

std::string parameters_text() {
  const Settings defaults;
  std::string out;
  for (const auto& spec : parameter_specs())
    out += fmt::format("{:<40} {:<11} {:>8}  {:<30} {}\n", spec.name, to_string(spec.type),
                       value_text(defaults, spec), range_text(spec), spec.description);
  return out;
}

void set_parameter(Settings& settings, std::string_view name, std::string_view value,
                   const std::string& source, std::size_t line) {
  const ParamSpec* spec = find_parameter(name);
  if (!spec)
    throw InputError(
        source, line,
        fmt::format("unknown parameter '{}' (stvo --print-params lists them all)", name));
  const auto bad = [&]() {
    throw InputError(
        source, line,
        fmt::format("{} = '{}' is invalid: expected {}", name, value, range_text(*spec)));
  };
  std::visit(
      [&](auto field) {
        auto& target = settings.*field;
        using T = std::decay_t<decltype(target)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (value == "true" || value == "1")
            target = true;
          else if (value == "false" || value == "0")
            target = false;
          else
            bad();
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (std::find(spec->choices.begin(), spec->choices.end(), value) == spec->choices.end())
            bad();
          target = std::string(value);
        } else {
          const auto number = parse_finite_double(value);
          if (!number || *number < spec->min || *number > spec->max) bad();
          if constexpr (std::is_same_v<T, int>) {
            if (!is_integral(*number)) bad();
            target = static_cast<int>(*number);
          } else {
            target = *number;
          }
        }
      },
      spec->field);
}

void apply_assignment(Settings& settings, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(
        "--set", 0,
        fmt::format("'{}' is not key=value (e.g. --set ORBextractor.nFeatures=1500)", assignment));
  set_parameter(settings, assignment.substr(0, eq), assignment.substr(eq + 1), "--set", 0);
}

void apply_yaml_file(Settings& settings, const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError(file.string(), 0, "cannot open the parameter file");
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), static_cast<std::size_t>(e.mark.line + 1),
                     "not valid YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap())
    throw InputError(file.string(), 0, "expected a flat mapping 'key: value', one per line");
  for (const auto& item : root) {
    const auto line = static_cast<std::size_t>(item.first.Mark().line + 1);
    if (!item.second.IsScalar())
      throw InputError(
          file.string(), line,
          fmt::format("value of '{}' must be a single number, bool or word", item.first.Scalar()));
    set_parameter(settings, item.first.Scalar(), item.second.Scalar(), file.string(), line);
  }
}

void validate_settings(const Settings& s) {
  if (s.min_th_fast > s.ini_th_fast)
    throw InputError(
        "parameters", 0,
        fmt::format("ORBextractor.minThFAST = {} must not exceed ORBextractor.iniThFAST = {}",
                    s.min_th_fast, s.ini_th_fast));
  if (s.th_low > s.th_high)
    throw InputError("parameters", 0,
                     fmt::format("Matcher.TH_LOW = {} must not exceed Matcher.TH_HIGH = {}",
                                 s.th_low, s.th_high));
}

}  // namespace slamtune::vo
