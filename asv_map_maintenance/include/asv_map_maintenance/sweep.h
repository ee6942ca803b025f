// One assembled laser sweep in the map frame, as published by the laser assembler.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_map_maintenance {

struct Sweep {
  double stamp_s = 0.0;                  // [s] sweep time (prior pose is taken at this time)
  std::vector<Eigen::Vector3f> points;   // [m] points in `map`
  std::vector<Eigen::Vector3f> origins;  // [m] sensor origin of each point in `map`
  std::vector<float> time_offsets_s;     // [s] per-point time relative to stamp_s (may be empty)
};

/// Counts of points dropped by sanitizeSweep.
struct SweepRejections {
  std::size_t non_finite = 0;
  std::size_t out_of_range = 0;
};

/// Removes non-finite points and points outside [min_range_m, max_range_m] of their own origin.
/// Throws std::invalid_argument when the sizes of points/origins/time offsets disagree.
SweepRejections sanitizeSweep(Sweep* sweep, double min_range_m, double max_range_m);

}  // namespace asv_map_maintenance
