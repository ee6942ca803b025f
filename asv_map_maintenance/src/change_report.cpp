#include "asv_map_maintenance/change_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace asv_map_maintenance {

namespace {

struct VoxelIndex {
  long long x, y, z;
  bool operator==(const VoxelIndex& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct VoxelHash {
  std::size_t operator()(const VoxelIndex& v) const {
    return static_cast<std::size_t>(v.x * 73856093LL ^ v.y * 19349663LL ^ v.z * 83492791LL);
  }
};
using VoxelPoints = std::unordered_map<VoxelIndex, std::vector<std::size_t>, VoxelHash>;

VoxelPoints staticVoxels(const PointMap& map, double voxel_m) {
  VoxelPoints voxels;
  for (const std::size_t i : map.staticIndices()) {
    const Eigen::Vector3f& p = map.positions()[i];
    voxels[VoxelIndex{static_cast<long long>(std::floor(p.x() / voxel_m)),
                      static_cast<long long>(std::floor(p.y() / voxel_m)),
                      static_cast<long long>(std::floor(p.z() / voxel_m))}]
        .push_back(i);
  }
  return voxels;
}

bool hasNeighbourIn(const VoxelIndex& v, const VoxelPoints& other) {
  for (long long dx = -1; dx <= 1; ++dx)
    for (long long dy = -1; dy <= 1; ++dy)
      for (long long dz = -1; dz <= 1; ++dz)
        if (other.count(VoxelIndex{v.x + dx, v.y + dy, v.z + dz})) return true;
  return false;
}

std::size_t pointsIn(const VoxelIndex& v, const VoxelPoints& voxels) {
  const auto it = voxels.find(v);
  return it == voxels.end() ? 0 : it->second.size();
}

std::vector<ChangeCluster> clustersOnlyIn(const VoxelPoints& mine, const VoxelPoints& other,
                                          const PointMap& map, std::size_t min_points,
                                          const DensityChange& density) {
  std::unordered_set<VoxelIndex, VoxelHash> changed;
  for (const auto& kv : mine) {
    const std::size_t n_mine = kv.second.size(), n_other = pointsIn(kv.first, other);
    const bool denser =
        density.enabled &&
        static_cast<double>(n_mine) >= density.ratio * static_cast<double>(n_other) &&
        n_mine >= n_other + density.min_gain_points;
    if (denser || !hasNeighbourIn(kv.first, other)) changed.insert(kv.first);
  }
  std::vector<ChangeCluster> clusters;
  std::unordered_set<VoxelIndex, VoxelHash> visited;
  for (const auto& seed : changed) {
    if (!visited.insert(seed).second) continue;
    ChangeCluster c;
    c.min_m = Eigen::Vector3d::Constant(INFINITY);
    c.max_m = Eigen::Vector3d::Constant(-INFINITY);
    std::vector<VoxelIndex> stack{seed};
    while (!stack.empty()) {
      const VoxelIndex v = stack.back();
      stack.pop_back();
      ++c.voxels;
      for (const std::size_t i : mine.at(v)) {
        const Eigen::Vector3d p = map.positions()[i].cast<double>();
        c.centroid_m += p;
        c.min_m = c.min_m.cwiseMin(p);
        c.max_m = c.max_m.cwiseMax(p);
        ++c.points;
      }
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const VoxelIndex n{v.x + dx, v.y + dy, v.z + dz};
            if (changed.count(n) && visited.insert(n).second) stack.push_back(n);
          }
    }
    if (c.points < min_points) continue;
    c.centroid_m /= static_cast<double>(c.points);
    clusters.push_back(c);
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const ChangeCluster& a, const ChangeCluster& b) { return a.points > b.points; });
  return clusters;
}

}  // namespace

ChangeReport compareSessions(const PointMap& before, const PointMap& after, double voxel_m,
                             std::size_t min_points, const DensityChange& density) {
  ChangeReport report;
  report.voxel_m = voxel_m;
  const VoxelPoints vb = staticVoxels(before, voxel_m);
  const VoxelPoints va = staticVoxels(after, voxel_m);
  report.appeared = clustersOnlyIn(va, vb, after, min_points, density);
  report.vanished = clustersOnlyIn(vb, va, before, min_points, density);
  return report;
}

std::string changeReportToYaml(const ChangeReport& report) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "# Session change report of asv_map_maintenance: static structure that appeared or\n"
      << "# vanished, as clusters of " << report.voxel_m << " m voxels (positions [m] in map)\n";
  out << "voxel_m: " << report.voxel_m << "\n";
  const auto list = [&out](const char* name, const std::vector<ChangeCluster>& clusters) {
    out << name << ":" << (clusters.empty() ? " []\n" : "\n");
    for (const auto& c : clusters) {
      out << "  - {points: " << c.points << ", voxels: " << c.voxels << ", centroid: ["
          << c.centroid_m.x() << ", " << c.centroid_m.y() << ", " << c.centroid_m.z() << "], min: ["
          << c.min_m.x() << ", " << c.min_m.y() << ", " << c.min_m.z() << "], max: [" << c.max_m.x()
          << ", " << c.max_m.y() << ", " << c.max_m.z() << "]}\n";
    }
  };
  list("appeared", report.appeared);
  list("vanished", report.vanished);
  return out.str();
}

}  // namespace asv_map_maintenance
