// Change report between two sessions' maps: voxel clusters of static structure that appeared
// (in the later map, not the earlier) or vanished (in the earlier, gone or dynamic in the later).
#pragma once

#include "asv_map_maintenance/point_map.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_map_maintenance {

struct ChangeCluster {
  std::size_t points = 0;                                // map points in the cluster
  std::size_t voxels = 0;                                // voxels of change_voxel_m
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();  // [m] in the map frame
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();       // [m] bounding box
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

struct ChangeReport {
  double voxel_m = 0.0;
  std::vector<ChangeCluster> appeared;
  std::vector<ChangeCluster> vanished;
};

/// A voxel also changed when it holds far more static points in one map than in the other: foliage
/// grown inside a bare tree's volume (the willow in April) fills voxels the bare branches already
/// touched. Map points keep a minimum spacing, so a surface saturates a voxel and the ratio only
/// fires on volumes that filled in.
struct DensityChange {
  bool enabled = true;
  double ratio = 3.0;                // [-] at least this many times the other map's points ...
  std::size_t min_gain_points = 10;  // [-] ... and at least this many more
};

/// Compares the static points (P(dynamic) below each map's static threshold) of two maps. A voxel
/// changed when it is occupied in one map and neither it nor its 26 neighbours are in the other
/// (sampling jitter across a voxel face is not a change), or when it is much denser (above).
/// Changed voxels are grouped by 26-connectivity; clusters with fewer than min_points points are
/// dropped.
ChangeReport compareSessions(const PointMap& before, const PointMap& after, double voxel_m,
                             std::size_t min_points,
                             const DensityChange& density = DensityChange());

/// YAML text of the report.
std::string changeReportToYaml(const ChangeReport& report);

}  // namespace asv_map_maintenance
