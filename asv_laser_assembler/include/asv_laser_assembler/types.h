// Plain data types of the ROS-free assembler core. Times are double seconds; the fixed frame is
// whatever frame the pose samples are expressed in (`map` on the boat).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace asv_laser_assembler {

/// One planar scan, mirroring sensor_msgs/LaserScan without owning its arrays (no copy per scan).
struct ScanView {
  double stamp = 0.0;            ///< [s] time of beam 0 (laser clock = ROS time)
  double angle_min = 0.0;        ///< [rad] angle of beam 0 about +z of the laser frame, 0 = +x
  double angle_increment = 0.0;  ///< [rad] between consecutive beams
  double time_increment = 0.0;   ///< [s] between consecutive beams
  double range_min = 0.0;        ///< [m] sensor limit from the driver
  double range_max = 0.0;        ///< [m] sensor limit from the driver
  /// The two fields below are checked only when `has_extent` (a converted sensor_msgs/LaserScan
  /// fills them; hand-made views may leave them out).
  bool has_extent = false;
  double angle_max = 0.0;         ///< [rad] angle of the last beam
  double scan_time = 0.0;         ///< [s] between scans (0 = unknown)
  const float* ranges = nullptr;  ///< [m]
  std::size_t num_ranges = 0;
  /// Device units; a scanner without intensities sends none (num_intensities == 0).
  const float* intensities = nullptr;
  std::size_t num_intensities = 0;
};

/// One assembled point. Layout = the PointCloud2 layout published on /laser/sweep (8 float32).
struct SweepPoint {
  float x, y, z;                       ///< [m] beam end point in the fixed frame
  float intensity;                     ///< device units (0 when the scanner sends none)
  float t_offset;                      ///< [s] beam time minus the sweep's start_time
  float origin_x, origin_y, origin_z;  ///< [m] laser optical centre in the fixed frame at beam time
};
static_assert(sizeof(SweepPoint) == 8 * sizeof(float), "SweepPoint must stay 8 packed floats");

/// Direction of the nod angle (calibrated encoder angle) during a half sweep.
enum class NodDirection : int8_t { kUnknown = 0, kIncreasing = 1, kDecreasing = -1 };

struct Sweep {
  double start_time =
      0.0;  ///< [s] reversal time that opened the sweep (first beam for the first one)
  double end_time = 0.0;                            ///< [s] time of the last point
  NodDirection direction = NodDirection::kUnknown;  ///< of the first stroke in the sweep
  std::vector<SweepPoint> points;                   ///< in beam-time order
  /// Beams with no return within range (REP-117: range +Inf), while the assembler produces them
  /// (scan.no_return_rays on and LaserAssembler::setNoReturnRaysWanted; empty otherwise):
  /// x, y, z = where the beam leaves the range (origin + range_max * direction), intensity 0.
  /// Free-space evidence for map maintenance (the beam went through whatever the map holds
  /// along it); never points of the cloud. In beam-time order.
  std::vector<SweepPoint> no_return;
};

/// Everything the assembler rejected or dropped, so that no loss is silent.
struct AssemblerCounters {
  std::uint64_t scans_received = 0;
  std::uint64_t scans_processed = 0;
  std::uint64_t scans_rejected_empty = 0;
  std::uint64_t scans_rejected_stamp = 0;  ///< non-finite, out-of-order or duplicate stamp
  /// time_increment negative or non-finite, scan longer than scan.max_duration or than its
  /// scan_time; scan_time negative or non-finite
  std::uint64_t scans_rejected_time_increment = 0;
  /// angle_min / angle_increment non-finite, zero increment, more than a turn, angle_max
  /// non-finite or more than one increment off angle_min + (n - 1) angle_increment
  std::uint64_t scans_rejected_angles = 0;
  std::uint64_t scans_rejected_range_limits = 0;    ///< range_min/max non-finite, < 0 or inverted
  std::uint64_t scans_rejected_intensity_size = 0;  ///< intensities neither empty nor one per beam
  std::uint64_t beams_total = 0;                    ///< beams of processed scans
  std::uint64_t beams_out_of_range = 0;  ///< non-finite or outside [range_min, range_max]
  std::uint64_t beams_no_return = 0;     ///< of those, +Inf kept as free-space rays (if produced)
  std::uint64_t beams_no_encoder = 0;    ///< outside the encoder buffer or inside an encoder gap
  std::uint64_t beams_encoder_stalled = 0;
  std::uint64_t beams_encoder_too_fast = 0;  ///< between two samples implying > encoder.max_rate
  std::uint64_t beams_no_pose = 0;           ///< outside the pose buffer or inside a pose gap
  std::uint64_t beams_bad_intensity = 0;     ///< non-finite intensity
  std::uint64_t points_assembled = 0;
  std::uint64_t encoder_samples_rejected = 0;  ///< non-finite, out-of-order or duplicate stamp
  std::uint64_t pose_samples_rejected = 0;     ///< non-finite, unnormalisable, out of order
  std::uint64_t sweeps_emitted = 0;
  std::uint64_t sweeps_rejected_too_few_points = 0;
  /// sweeps closed early because no beam had an encoder angle for sweep.max_gap (stall, outage,
  /// time jump): the points before the outage are not stitched to those after it
  std::uint64_t sweeps_closed_by_gap = 0;
  std::uint64_t sweeps_closed_too_long = 0;  ///< longer than sweep.max_duration without reversal
  std::uint64_t encoder_restarts = 0;        ///< resetEncoder() calls (encoder clock jumped back)
};

}  // namespace asv_laser_assembler
