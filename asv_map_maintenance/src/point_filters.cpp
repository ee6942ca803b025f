#include "asv_map_maintenance/point_filters.h"

#include "asv_map_maintenance/sweep.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numeric>
#include <random>
#include <stdexcept>

namespace asv_map_maintenance {

std::uint64_t voxelKey(const Eigen::Vector3f& p, float inverse_voxel_size) {
  constexpr std::int64_t kOffset = 1 << 20;
  constexpr std::uint64_t kMask = (1u << 21) - 1u;
  const auto axis = [&](float v) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(v * inverse_voxel_size)) + kOffset;
    return static_cast<std::uint64_t>(i) & kMask;
  };
  return (axis(p.x()) << 42) | (axis(p.y()) << 21) | axis(p.z());
}

std::vector<Eigen::Vector3f> voxelFilter(const std::vector<Eigen::Vector3f>& points,
                                         double voxel_size_m) {
  if (voxel_size_m <= 0.0) return points;
  const float inv = static_cast<float>(1.0 / voxel_size_m);
  struct Acc {
    Eigen::Vector3d sum;
    int count;
  };
  // Voxels in the order their first point comes, each point added in its own order; found by
  // open addressing (a table of at least twice the points, linear probing): one registration
  // filters its sweep with it, so a node-based map's allocations would dominate.
  std::size_t table_size = 16;
  while (table_size < 2 * points.size()) table_size *= 2;
  const std::size_t mask = table_size - 1;
  constexpr std::uint32_t kEmpty = 0xffffffffu;
  std::vector<std::uint64_t> keys(table_size);
  std::vector<std::uint32_t> slots(table_size, kEmpty);
  std::vector<Acc> acc;
  acc.reserve(points.size() / 2 + 1);
  for (const auto& p : points) {
    const std::uint64_t key = voxelKey(p, inv);
    // Fibonacci hashing spreads the packed axis bits over the table.
    std::size_t h = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> 32) & mask;
    while (slots[h] != kEmpty && keys[h] != key) h = (h + 1) & mask;
    if (slots[h] == kEmpty) {
      keys[h] = key;
      slots[h] = static_cast<std::uint32_t>(acc.size());
      acc.push_back(Acc{p.cast<double>(), 1});
    } else {
      acc[slots[h]].sum += p.cast<double>();
      ++acc[slots[h]].count;
    }
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(acc.size());
  for (const auto& a : acc) out.push_back((a.sum / a.count).cast<float>());
  return out;
}

std::vector<Eigen::Vector3f> randomSubsample(const std::vector<Eigen::Vector3f>& points,
                                             std::size_t max_points, std::uint32_t seed) {
  if (points.size() <= max_points) return points;
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  // Partial Fisher-Yates: the first max_points entries become a uniform sample.
  for (std::size_t i = 0; i < max_points; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, order.size() - 1);
    std::swap(order[i], order[pick(rng)]);
  }
  order.resize(max_points);
  std::sort(order.begin(), order.end());
  std::vector<Eigen::Vector3f> out;
  out.reserve(max_points);
  for (const auto i : order) out.push_back(points[i]);
  return out;
}

void transformSweep(const Eigen::Isometry3d& T, Sweep* sweep) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (auto* cloud :
       {&sweep->points, &sweep->origins, &sweep->no_return_ends, &sweep->no_return_origins}) {
    for (auto& p : *cloud) p = Tf * p;
  }
}

SweepRejections sanitizeSweep(Sweep* sweep, double min_range_m, double max_range_m) {
  const std::size_t n = sweep->points.size();
  if (sweep->origins.size() != n) {
    throw std::invalid_argument("sweep has " + std::to_string(n) + " points but " +
                                std::to_string(sweep->origins.size()) + " origins");
  }
  const bool has_times = !sweep->time_offsets_s.empty();
  if (has_times && sweep->time_offsets_s.size() != n) {
    throw std::invalid_argument("sweep has " + std::to_string(n) + " points but " +
                                std::to_string(sweep->time_offsets_s.size()) + " time offsets");
  }
  if (sweep->no_return_ends.size() != sweep->no_return_origins.size()) {
    throw std::invalid_argument("sweep has " + std::to_string(sweep->no_return_ends.size()) +
                                " rays without return but " +
                                std::to_string(sweep->no_return_origins.size()) + " origins");
  }
  SweepRejections rejected;
  std::size_t rays_kept = 0;
  for (std::size_t i = 0; i < sweep->no_return_ends.size(); ++i) {
    if (!sweep->no_return_ends[i].allFinite() || !sweep->no_return_origins[i].allFinite()) {
      ++rejected.no_return_non_finite;
      continue;
    }
    sweep->no_return_ends[rays_kept] = sweep->no_return_ends[i];
    sweep->no_return_origins[rays_kept] = sweep->no_return_origins[i];
    ++rays_kept;
  }
  sweep->no_return_ends.resize(rays_kept);
  sweep->no_return_origins.resize(rays_kept);
  const double min2 = min_range_m * min_range_m;
  const double max2 = max_range_m * max_range_m;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = sweep->points[i];
    const Eigen::Vector3f& o = sweep->origins[i];
    const bool time_ok = !has_times || std::isfinite(sweep->time_offsets_s[i]);
    if (!p.allFinite() || !o.allFinite() || !time_ok) {
      ++rejected.non_finite;
      continue;
    }
    const double r2 = (p - o).squaredNorm();
    if (r2 < min2 || r2 > max2) {
      ++rejected.out_of_range;
      continue;
    }
    sweep->points[kept] = p;
    sweep->origins[kept] = o;
    if (has_times) sweep->time_offsets_s[kept] = sweep->time_offsets_s[i];
    ++kept;
  }
  sweep->points.resize(kept);
  sweep->origins.resize(kept);
  if (has_times) sweep->time_offsets_s.resize(kept);
  return rejected;
}

Sweep withNoReturnReadings(const Sweep& sweep, double ray_range_m) {
  Sweep readings;
  readings.stamp_s = sweep.stamp_s;
  const std::size_t n = sweep.points.size() + sweep.no_return_ends.size();
  readings.points.reserve(n);
  readings.origins.reserve(n);
  readings.points = sweep.points;
  readings.origins = sweep.origins;
  const float range = static_cast<float>(ray_range_m);
  for (std::size_t i = 0; i < sweep.no_return_ends.size(); ++i) {
    const Eigen::Vector3f& o = sweep.no_return_origins[i];
    const Eigen::Vector3f ray = sweep.no_return_ends[i] - o;
    const float length = ray.norm();
    readings.points.push_back(length > range ? Eigen::Vector3f(o + ray * (range / length))
                                             : sweep.no_return_ends[i]);
    readings.origins.push_back(o);
  }
  if (!sweep.time_offsets_s.empty()) {
    readings.time_offsets_s = sweep.time_offsets_s;
    readings.time_offsets_s.resize(n, 0.f);  // a ray never confirms: its time is never used
  }
  return readings;
}

}  // namespace asv_map_maintenance
