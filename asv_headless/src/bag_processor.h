// The headless pipeline: bag in, results folder out (see process_bag.cpp).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "bag_inputs.h"

namespace asv_headless {

struct ProcessOptions {
  std::string input_bag;
  std::string output_dir;
  std::string previous_map;  // map.pcd of an earlier session ("" = start a new map)
  bool show_progress = true;

  // From the headless YAML (launch_files/config/headless.yaml); every key documented there.
  std::vector<std::string> filters;  // subset of ic, mb3d, mbcf
  std::string pose_source;           // filter whose poses assemble the laser and make TF
  std::string ic_config, mb3d_config, mbcf_config;  // [path] "" = the package default
  bool laser_enabled = true;
  std::string assembler_config;      // [path] "" = package default
  double scan_pose_margin_s = 0.05;  // [s] a scan waits until poses cover it by this much
  bool map_enabled = true;
  std::string map_config;  // [path] "" = package default
  // Accepted registrations are fused by the estimators that can (MB3D, MBCF) as map fixes;
  // the map's anchor comes from <previous_map>.anchor.yaml when present.
  bool map_feedback = false;
  bool compare_without_map = true;  // also run each fed filter without fixes ("<name>_own")
  std::string truth_source;         // odometry | prism | none
  Eigen::Vector3d prism_lever_arm{0.0, 0.0, 1.16};  // [m] in base_link
  double discontinuity_period_s = 0.0;              // [s] 0 = each filter's own samples
  bool write_bag = true;
  bool bag_sweeps = true;
  InputOptions inputs;  // topics, heading source, datum, mountings of bags without /tf_static
};

/// Reads the headless YAML strictly (every key required, unknown keys rejected) into `options`.
void loadProcessConfig(const std::string& path, ProcessOptions* options);

struct ProcessSummary {
  std::string markdown;  // the short summary also written to <output>/summary.md
  /// Filters that diverged (and were reset) during the run: their figures are not results.
  std::vector<std::string> diverged_filters;
};

class BagProcessor {
 public:
  explicit BagProcessor(ProcessOptions options);
  /// Throws std::runtime_error naming the missing topic/frame or the unreadable file.
  ProcessSummary run();

 private:
  ProcessOptions options_;
};

}  // namespace asv_headless
