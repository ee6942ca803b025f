// Motion-compensated assembly of a nodding 2D laser into one cloud per sweep.
//
// Every beam i of a scan gets its own time t_i = stamp + i * time_increment. The encoder is
// interpolated at t_i + encoder_time_offset (motor clock) and the vehicle pose at t_i (linear
// position, slerp attitude), so that motion during the 2-3 s of a nod does not smear the cloud:
//   p_fixed = T_fixed_base(t_i) T_base_mount R_axis(scale (enc - zero)) T_axis_laser (r cos a, r
//   sin a, 0)
// Slerp and the axis rotation are evaluated exactly at the first beam of every sample interval and
// advanced by a constant per-beam rotation inside it (exact: rotations about one axis commute),
// which keeps a 1081-beam scan far below the 50 us budget without any transcendental per beam.
//
// The caller feeds encoder and pose samples covering a scan before handing over the scan (the
// ROS wrapper delays scans by the TF latency, the bag tool loads the streams first). Beams
// without encoder or pose are dropped and counted, never given a neighbour's pose.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asv_laser_assembler/assembler_config.h"
#include "asv_laser_assembler/time_buffers.h"
#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {

class LaserAssembler {
 public:
  /// Throws std::invalid_argument when `config.validate()` fails.
  explicit LaserAssembler(const AssemblerConfig& config);

  SampleStatus addEncoderSample(double time_motor_clock, double angle);
  SampleStatus addPoseSample(double time, const Eigen::Vector3d& position_in_fixed,
                             const Eigen::Quaterniond& fixed_from_base);
  /// Replaces T_base_mount (e.g. once it is known from TF).
  void setBaseToMount(const Eigen::Isometry3d& base_to_mount);
  /// Whether anybody consumes the rays without return (Sweep::no_return); default true. They are
  /// produced only while this and config().no_return_rays are both on: they add half again to the
  /// time of a sparse scan (640 rays beside 400 returns), so a user without a consumer (the nodelet
  /// without a subscriber, a headless run without the map's dynamic update) turns them off. Takes
  /// effect from the next scan; turning them off drops the rays of the sweep in progress (nobody
  /// will read them), turning them on mid-sweep gives that sweep the rays of the scans from then on
  /// only. The points are the same either way (bitwise).
  void setNoReturnRaysWanted(bool wanted);
  /// True while the rays without return are produced (see setNoReturnRaysWanted()).
  bool producesNoReturnRays() const { return config_.no_return_rays && no_return_rays_wanted_; }

  /// Assembles one scan; returns false when the whole scan was rejected (see counters()).
  bool addScan(const ScanView& scan);
  /// Closes the sweep in progress (end of data) so that takeSweeps() returns it.
  void flush();
  /// Completed sweeps since the last call, oldest first.
  std::vector<Sweep> takeSweeps();
  /// Optional: hands back a sweep from takeSweeps() whose points and rays are no longer needed
  /// (e.g. copied into a message). Later sweeps then fill its vectors instead of growing fresh
  /// ones, i.e. without reallocation copies and without faulting in new pages (a few MB per
  /// sweep). Outputs are the same either way; at most one spare set is kept.
  void recycle(Sweep&& sweep);
  /// Drops buffered samples older than laser-clock `time` [s] (memory bound for live use).
  void discardBefore(double time);
  /// Forgets every encoder sample (the encoder clock jumped back: its old samples would make
  /// every new one look out of order). Counted in encoder_restarts.
  void resetEncoder();

  const AssemblerCounters& counters() const { return counters_; }
  const AssemblerConfig& config() const { return config_; }
  const EncoderBuffer& encoderBuffer() const { return encoder_; }
  const PoseBuffer& poseBuffer() const { return poses_; }
  /// Points of the sweep in progress (not yet closed by a reversal).
  std::size_t pendingPoints() const { return current_.points.size(); }

 private:
  struct BeamGeometry {
    // Beam direction terms in base_link: R_bm * (u_par, u_perp, k x u) of the unit beam u.
    Eigen::Vector3d parallel, perpendicular, cross;
  };
  void updateBeamCache(const ScanView& scan);
  void rebuildConstantTerms();
  /// Nod-direction tracking; may close the sweep in progress at the last extremum.
  void trackNod(double nod_angle, double time);
  void closeSweep(std::size_t split_index, double split_time, NodDirection next_direction);
  /// Gives `sweep` the (emptied) spare vectors of recycle() when they are larger than its own.
  void takeSpareVectors(Sweep* sweep);
  void emit(Sweep&& sweep);

  AssemblerConfig config_;
  bool no_return_rays_wanted_ = true;
  EncoderBuffer encoder_;
  PoseBuffer poses_;
  AssemblerCounters counters_;

  // Terms of the laser origin (the T_axis_laser translation) in base_link, split as BeamGeometry.
  Eigen::Vector3d origin_parallel_, origin_perpendicular_, origin_cross_;
  std::vector<BeamGeometry> beam_cache_;
  double cached_angle_min_ = 0.0, cached_angle_increment_ = 0.0;
  bool cache_valid_ = false;

  double last_scan_stamp_ = 0.0;  ///< [s] of the last scan with a beam that reached the sweep
  bool have_last_scan_ = false;
  double last_tracked_time_ = 0.0;  ///< [s] newest beam that reached the sweep segmentation

  // Sweep segmentation state (nod angle = calibrated encoder angle [rad]).
  Sweep current_;
  bool current_started_ = false;
  NodDirection direction_ = NodDirection::kUnknown;
  double reference_angle_ = 0.0;    ///< [rad] first angle while the direction is still unknown
  double extremum_angle_ = 0.0;     ///< [rad]
  double extremum_time_ = 0.0;      ///< [s]
  std::size_t extremum_index_ = 0;  ///< index in current_.points of the first point at/after it
  std::vector<Sweep> completed_;
  std::vector<SweepPoint> spare_points_, spare_rays_;  ///< capacity handed back by recycle()
};

}  // namespace asv_laser_assembler
