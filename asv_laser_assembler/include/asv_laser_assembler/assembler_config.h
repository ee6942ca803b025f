// Calibration and limits of the assembler core, loaded from config/assembler.yaml through
// asv_common::StrictConfig (the ROS wrapper reads its own `ros.*` keys from the same file).
#pragma once

#include <string>

#include <Eigen/Geometry>

namespace asv_common {
class StrictConfig;
}

namespace asv_laser_assembler {

enum class SweepMode { kHalf, kFull };

struct AssemblerConfig {
  Eigen::Isometry3d base_to_mount = Eigen::Isometry3d::Identity();  ///< T_base_mount
  Eigen::Vector3d nod_axis_in_mount = -Eigen::Vector3d::UnitY();    ///< unit axis in laser_mount
  double encoder_zero = 0.0;                                        ///< [rad]
  double encoder_scale = 1.0;        ///< [-] nod angle per encoder unit
  double encoder_time_offset = 0.0;  ///< [s] encoder clock minus laser clock
  Eigen::Isometry3d axis_to_laser = Eigen::Isometry3d::Identity();  ///< T_axis_laser

  double max_scan_duration = 0.05;  ///< [s]
  double range_min = 0.1;           ///< [m]
  double range_max = 30.0;          ///< [m]
  bool no_return_rays = true;       ///< keep +Inf beams as Sweep::no_return (free space)
  double max_encoder_gap = 0.05;    ///< [s]
  double stall_timeout = 0.5;       ///< [s]
  double stall_tolerance = 1e-4;    ///< [rad]
  double max_encoder_rate = 10.0;   ///< [rad/s] of nod angle; faster intervals are not trusted
  double max_pose_gap = 0.05;       ///< [s]

  SweepMode sweep_mode = SweepMode::kHalf;
  double reversal_hysteresis = 0.0087;  ///< [rad]
  int min_sweep_points = 100;
  /// [s] the sweep in progress is closed when no beam had an encoder angle for this long
  double max_sweep_gap = 1.0;
  /// [s] a sweep in progress longer than this is closed (a nod that never reverses)
  double max_sweep_duration = 20.0;

  /// Empty when consistent, else a message naming the offending field.
  std::string validate() const;
};

/// Reads the `calibration.*`, `scan.*`, `encoder.*`, `pose.*` and `sweep.*` keys. Errors are
/// recorded in `config` (the caller reads its own keys, then calls config.finish()).
AssemblerConfig readAssemblerConfig(asv_common::StrictConfig* config);

/// Settings of the ROS wrapper (`ros.*` keys); plain values, so the core can validate them too.
struct NodeOptions {
  std::string fixed_frame = "map";
  std::string base_frame = "base_link";
  std::string mount_frame = "laser_mount";
  bool mount_from_tf = true;
  double tf_sample_period = 0.0025;  ///< [s]
  double tf_wait = 0.1;              ///< [s]
  double buffer_duration = 5.0;      ///< [s]
  /// [s] scans, encoder samples and TF stamped further ahead of the clock are rejected
  double max_stamp_lead = 1.0;
  /// [s] a stream (or the clock) whose stamps go back by more than this restarts (bag loop)
  double max_backward_jump = 1.0;
  double diagnostics_period = 1.0;  ///< [s] /diagnostics publication period
};
NodeOptions readNodeOptions(asv_common::StrictConfig* config);

/// Rotation from [roll, pitch, yaw] [rad], ZYX convention (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);

}  // namespace asv_laser_assembler
