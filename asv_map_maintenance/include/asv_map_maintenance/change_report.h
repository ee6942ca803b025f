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

/// Compares the static points (P(dynamic) below each map's static threshold) of two maps. A voxel
/// changed when it is occupied in one map and neither it nor its 26 neighbours are in the other
/// (sampling jitter across a voxel face is not a change). Changed voxels are grouped by
/// 26-connectivity; clusters with fewer than min_points points are dropped.
ChangeReport compareSessions(const PointMap& before, const PointMap& after, double voxel_m,
                             std::size_t min_points);

/// YAML text of the report.
std::string changeReportToYaml(const ChangeReport& report);

}  // namespace asv_map_maintenance
