// Density filters of the registration input (libpointmatcher VoxelGrid + RandomSampling).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace asv_map_maintenance {

/// Centroid of the points in each occupied voxel of edge `voxel_size_m` [m] (<= 0: copy).
std::vector<Eigen::Vector3f> voxelFilter(const std::vector<Eigen::Vector3f>& points,
                                         double voxel_size_m);

/// At most `max_points` points drawn without replacement with a fixed seed (order kept).
std::vector<Eigen::Vector3f> randomSubsample(const std::vector<Eigen::Vector3f>& points,
                                             std::size_t max_points, std::uint32_t seed);

/// Integer voxel key of a point, packed for hashing (21 bits per axis, about +-1e6 voxels).
std::uint64_t voxelKey(const Eigen::Vector3f& p, float inverse_voxel_size);

}  // namespace asv_map_maintenance
