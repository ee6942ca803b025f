// One assembled laser sweep in the map frame, as published by the laser assembler.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_map_maintenance {

struct Sweep {
  double stamp_s = 0.0;                  // [s] sweep time (prior pose is taken at this time)
  std::vector<Eigen::Vector3f> points;   // [m] points in `map`
  std::vector<Eigen::Vector3f> origins;  // [m] sensor origin of each point in `map`
  std::vector<float> time_offsets_s;     // [s] per-point time relative to stamp_s (may be empty)
  // Beams without return within the laser's range (REP-117 +Inf; /laser/sweep_no_return): where
  // each leaves the range and its sensor origin, in `map`. Evidence for the dynamic update only
  // (the beam went through whatever the map holds along it: the water behind a boat that left);
  // never registered, never added to the map. May be empty.
  std::vector<Eigen::Vector3f> no_return_ends;
  std::vector<Eigen::Vector3f> no_return_origins;
};

/// Moves a sweep rigidly (points, origins, rays without return): T maps its frame into the target.
void transformSweep(const Eigen::Isometry3d& T, Sweep* sweep);

/// Counts of points dropped by sanitizeSweep.
struct SweepRejections {
  std::size_t non_finite = 0;
  std::size_t out_of_range = 0;
  std::size_t no_return_non_finite = 0;  // rays without return dropped for a non-finite end/origin
};

/// Removes non-finite points and points outside [min_range_m, max_range_m] of their own origin,
/// and non-finite rays without return. Throws std::invalid_argument when the sizes of
/// points/origins/time offsets or of the no-return ends/origins disagree.
SweepRejections sanitizeSweep(Sweep* sweep, double min_range_m, double max_range_m);

/// The readings of the dynamic update with the free-space evidence: the sweep's points, then
/// each ray without return as a reading at ray_range_m from its origin (shorter rays keep their
/// length). Beyond ray_range_m a ray says nothing, so map points there count as occluded; the
/// bound keeps the update's reach (and cost) near that of the returns.
Sweep withNoReturnReadings(const Sweep& sweep, double ray_range_m);

}  // namespace asv_map_maintenance
