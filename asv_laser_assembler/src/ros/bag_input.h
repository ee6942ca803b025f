// Headless assembly straight from a bag, with the same core as the nodelet: used by the
// assemble_bag and pole_experiment commands and their tests.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {

class BagInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where the vehicle pose (T_fixed_base) comes from.
struct PoseSource {
  enum class Kind { kOdometryTopic, kTf, kTumFile };
  Kind kind = Kind::kOdometryTopic;
  std::string location;  ///< odometry topic (nav_msgs/Odometry) or TUM file; unused for kTf
  /// kOdometryTopic only: read the topic from this bag instead of the scan bag (e.g. the output
  /// of an estimator run over the scan bag); empty = the scan bag.
  std::string odometry_bag;
  /// Keep only the yaw of the attitude: the 2D estimate of the paper's baseline.
  bool ignore_roll_pitch = false;

  /// Parses "odom:/topic", "odom:/topic@/other.bag", "tf" or "tum:/path", each optionally
  /// followed by ":flat".
  static PoseSource parse(const std::string& text);
  std::string describe() const;
};

struct BagAssemblyOptions {
  std::string bag_path;
  std::string scan_topic = "/laser/scan";
  std::string encoder_topic = "/laser/encoder";
  PoseSource pose_source;
  AssemblerConfig config;
  NodeOptions node_options;  ///< frames, mount_from_tf, tf_sample_period
  /// Whether the sweeps need their rays without return (LaserAssembler::setNoReturnRaysWanted):
  /// off, the +Inf beams cost what any out-of-range beam does.
  bool no_return_rays_wanted = true;
  /// The paper's pole experiment tracks the boat with a theodolite "to eliminate distortion
  /// caused by linear motion": when set, every pose keeps the source's attitude R but takes its
  /// position from this geometry_msgs/PointStamped track of the prism in the fixed frame, as
  /// prism - R * lever (lever = base -> prism_frame from /tf_static), interpolated linearly.
  /// Poses further than max_prism_gap_s from a prism fix are dropped (beams then count as
  /// without pose). Empty = the source's own position.
  std::string prism_topic;
  std::string prism_frame = "prism";
  double max_prism_gap_s = 0.5;  ///< [s]
};

/// Assembles every scan of the bag; `on_sweep` receives each sweep (the last one flushed at the
/// end). Throws BagInputError naming the problem (unreadable bag, missing topic, no mount TF,
/// pose frames not matching the configuration).
AssemblerCounters assembleBag(const BagAssemblyOptions& options,
                              const std::function<void(const Sweep&)>& on_sweep);

/// One-line summary of the counters for logs.
std::string summarise(const AssemblerCounters& counters);

}  // namespace asv_laser_assembler
