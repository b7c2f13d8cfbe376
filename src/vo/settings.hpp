#pragma once
// Every constant of stvo, as plain fields with their defaults. The parameter table
// (parameters.hpp) gives each field a dotted name, type, valid range and description; the
// pipeline reads only this struct, so a value can never be used without having been validated.

#include <string>

namespace slamtune::vo {

struct Settings {
  // --- ORB extractor (names and defaults follow ORB-SLAM2's settings files) ---
  int n_features = 2000;        // ORBextractor.nFeatures
  double scale_factor = 1.2;    // ORBextractor.scaleFactor
  int n_levels = 8;             // ORBextractor.nLevels
  int ini_th_fast = 20;         // ORBextractor.iniThFAST
  int min_th_fast = 7;          // ORBextractor.minThFAST
  int cell_size = 32;           // ORBextractor.cellSize
  int edge_threshold = 19;      // ORBextractor.edgeThreshold
  double blur_sigma = 2.0;      // ORBextractor.blurSigma
  double right_features = 1.0;  // ORBextractor.rightFeatureRatio

  // --- Stereo matching ---
  double th_depth = 35.0;           // ThDepth (close points: depth < ThDepth * baseline)
  double min_depth = 0.5;           // Stereo.minDepth (m)
  double min_disparity = 0.5;       // Stereo.minDisparity (px)
  double row_tolerance = 2.0;       // Stereo.rowTolerance (px at level 0, times scale)
  int stereo_th_orb = 75;           // Stereo.TH_ORB
  int sad_window = 5;               // Stereo.sadWindow (half size)
  int sad_search = 5;               // Stereo.sadSearch (half range, px at the keypoint's level)
  double sad_outlier_factor = 2.1;  // Stereo.sadOutlierFactor

  // --- Descriptor matcher ---
  int th_high = 100;                   // Matcher.TH_HIGH
  int th_low = 50;                     // Matcher.TH_LOW
  double ratio_motion = 0.9;           // Matcher.ratioMotion
  double ratio_local_map = 0.8;        // Matcher.ratioLocalMap
  double ratio_relocalisation = 0.75;  // Matcher.ratioRelocalisation
  bool check_orientation = true;       // Matcher.checkOrientation
  int histo_length = 30;               // Matcher.histoLength

  // --- Tracking ---
  bool use_motion_model = true;      // Tracking.useMotionModel
  double motion_window = 7.0;        // Tracking.motionWindow
  double motion_retry_factor = 2.0;  // Tracking.motionRetryFactor
  int min_motion_matches = 20;       // Tracking.minMotionMatches
  double local_map_window = 3.0;     // Tracking.localMapWindow
  int min_inliers = 30;              // Tracking.minInliers
  int min_inliers_relocalised = 50;  // Tracking.minInliersAfterRelocalisation
  int max_lost_frames = 20;          // Tracking.maxLostFrames
  double max_view_angle_cos = 0.5;   // Tracking.viewingCosLimit
  bool ransac_every_frame = true;    // Tracking.ransacEveryFrame

  // --- Pose-only optimisation ---
  int pose_rounds = 4;                  // PoseOptimization.rounds
  int pose_iterations = 10;             // PoseOptimization.iterations
  double chi2_mono = 5.991;             // PoseOptimization.chi2Mono
  double chi2_stereo = 7.815;           // PoseOptimization.chi2Stereo
  std::string robust_kernel = "huber";  // PoseOptimization.robustKernel

  // --- PnP RANSAC ---
  int ransac_iterations = 100;      // PnP.ransacIterations
  double ransac_threshold = 3.0;    // PnP.reprojectionThreshold (px)
  int pnp_min_inliers = 15;         // PnP.minInliers
  double ransac_confidence = 0.99;  // PnP.confidence

  // --- Keyframes ---
  double kf_tracked_ratio = 0.75;   // KeyFrame.minTrackedRatio
  int kf_max_frames = 10;           // KeyFrame.maxFrames
  int kf_min_frames = 0;            // KeyFrame.minFrames
  int kf_close_tracked = 100;       // KeyFrame.closeTrackedMin
  int kf_close_untracked = 70;      // KeyFrame.closeUntrackedMin
  int kf_min_new_points = 100;      // KeyFrame.minNewPoints
  double kf_redundant_ratio = 0.9;  // KeyFrame.redundantRatio
  int kf_redundant_observers = 3;   // KeyFrame.redundantObservers

  // --- Local map and bundle adjustment ---
  int local_map_keyframes = 20;  // LocalMap.maxKeyFrames
  bool local_ba = true;          // LocalBA.enabled
  int ba_window = 6;             // LocalBA.windowSize
  int ba_iterations = 5;         // LocalBA.iterations
  // 0 by default: on the real KITTI drive the refine pass mostly stopped after one iteration,
  // and t_err over 3 seeds of the 1000-frame synthetic street stayed the same without it
  // (bench/stvo.md); it cost a Ceres preprocessing and a Jacobian evaluation per keyframe,
  // about a quarter of local BA's time.
  int ba_refine_iterations = 0;         // LocalBA.refineIterations
  double ba_function_tolerance = 1e-6;  // LocalBA.functionTolerance
  std::string ba_kernel = "huber";      // LocalBA.robustKernel

  // --- Map points and the map ---
  int mp_min_observations = 3;       // MapPoint.minObservations
  double mp_min_found_ratio = 0.25;  // MapPoint.minFoundRatio
  int mp_cull_age = 2;               // MapPoint.cullAge
  int map_max_keyframes = 100;       // Map.maxKeyFrames

  // --- Initialisation ---
  int init_min_keypoints = 500;  // Initialization.minKeyPoints
  int init_min_stereo = 100;     // Initialization.minStereoPoints

  // --- Deliberately ignored (to check that a sensitivity analysis can say "not significant") ---
  double placebo = 0.5;  // Debug.placebo
};

}  // namespace slamtune::vo
