#include "asv_map_maintenance/point_map.h"

#include "asv_map_maintenance/point_filters.h"
#include "parallel.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace asv_map_maintenance {

namespace {
const Eigen::Vector3f kNoNormal =
    Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
}

PointMap::PointMap(const MapParams& map_params, const MapFilterParams& filter_params)
    : params_(map_params), filter_params_(filter_params) {}

void PointMap::clear() {
  positions_.clear();
  normals_.clear();
  p_dynamic_.clear();
  observations_.clear();
  first_seen_s_.clear();
  last_seen_s_.clear();
  evidence_.clear();
  tree_.clear();
  indexed_count_ = 0;
  pending_voxels_.clear();
  metadata_.sessions_seen = 0;
}

void PointMap::reserve(std::size_t points) {
  positions_.reserve(points);
  normals_.reserve(points);
  p_dynamic_.reserve(points);
  observations_.reserve(points);
  first_seen_s_.reserve(points);
  last_seen_s_.reserve(points);
  evidence_.reserve(points);
}

void PointMap::appendRaw(const Eigen::Vector3f& position, const Eigen::Vector3f& normal,
                         float p_dynamic, std::uint32_t observations, double first_seen_s,
                         double last_seen_s, const PointEvidence& evidence) {
  positions_.push_back(position);
  normals_.push_back(normal);
  p_dynamic_.push_back(p_dynamic);
  observations_.push_back(observations);
  first_seen_s_.push_back(first_seen_s);
  last_seen_s_.push_back(last_seen_s);
  evidence_.push_back(evidence);
}

void PointMap::beginSession() {
  for (PointEvidence& e : evidence_) e.session_hits = -1.f;
}

AddPointsResult PointMap::addPoints(const std::vector<Eigen::Vector3f>& points, double stamp_s,
                                    double prior_dynamic) {
  AddPointsResult result;
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("PointMap::addPoints: non-finite point");
  }
  const float d = static_cast<float>(params_.new_point_distance_m);
  const float inv_voxel = 1.0f / d;
  // The tree queries (most of the cost) in parallel, then the voxel hash and the appends in the
  // reading's order: the same map for any thread count.
  const std::int64_t n = static_cast<std::int64_t>(points.size());
  std::vector<char> near_indexed(points.size());
  const int workers = workerThreads(filter_params_.threads);
  parallelFor(n, 1024, workers, [&](std::int64_t begin, std::int64_t end, int) {
    for (std::int64_t i = begin; i < end; ++i) {
      float d2 = 0.f;
      near_indexed[i] = tree_.nearest(points[i], d * d, &d2) >= 0;
    }
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (near_indexed[i] || !pending_voxels_.insert(voxelKey(p, inv_voxel)).second) {
      ++result.near_existing;
      continue;
    }
    if (static_cast<std::int64_t>(positions_.size()) >= params_.max_points) {
      ++result.map_full;
      continue;
    }
    appendRaw(p, kNoNormal, static_cast<float>(prior_dynamic), 1u, stamp_s, stamp_s);
    ++result.added;
  }
  return result;
}

bool PointMap::indexStale() const {
  const std::size_t pending = positions_.size() - indexed_count_;
  if (pending == 0) return false;
  if (indexed_count_ == 0) return true;
  return static_cast<double>(pending) >
         params_.rebuild_fraction * static_cast<double>(indexed_count_);
}

bool PointMap::rebuildIndexIfStale() {
  if (!indexStale()) return false;
  rebuildIndex();
  return true;
}

void PointMap::rebuildIndex() {
  tree_.build(positions_, filter_params_.kdtree_leaf_size, filter_params_.threads);
  const std::size_t first_new = indexed_count_;
  indexed_count_ = positions_.size();
  pending_voxels_.clear();
  computeNormals(first_new, /*only_missing=*/true);
}

void PointMap::recomputeAllNormals() {
  if (indexed_count_ != positions_.size()) rebuildIndex();
  computeNormals(0, /*only_missing=*/false);
}

void PointMap::computeNormals(std::size_t first, bool only_missing) {
  // Each normal depends only on the tree: any thread count gives the same normals.
  const std::int64_t n = static_cast<std::int64_t>(positions_.size());
  const int workers = workerThreads(filter_params_.threads);
  std::vector<std::vector<int>> idx(static_cast<std::size_t>(workers));
  std::vector<std::vector<float>> d2(static_cast<std::size_t>(workers));
  parallelFor(n - static_cast<std::int64_t>(first), 512, workers,
              [&](std::int64_t begin, std::int64_t end, int worker) {
                for (std::int64_t i = begin + static_cast<std::int64_t>(first);
                     i < end + static_cast<std::int64_t>(first); ++i) {
                  if (!only_missing || !normals_[i].allFinite())
                    computeNormal(i, &idx[worker], &d2[worker]);
                }
              });
}

void PointMap::computeNormal(std::size_t i, std::vector<int>* idx, std::vector<float>* d2) {
  const float r = static_cast<float>(filter_params_.normal_max_radius_m);
  tree_.knn(positions_[i], filter_params_.normal_knn, r * r, idx, d2);
  if (idx->size() < 3) {
    normals_[i] = kNoNormal;
    return;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const int j : *idx) mean += positions_[j].cast<double>();
  mean /= static_cast<double>(idx->size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const int j : *idx) {
    const Eigen::Vector3d v = positions_[j].cast<double>() - mean;
    cov += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  // A line or a single repeated point has no plane: its normal stays undefined.
  if (eig.eigenvalues()(1) <= 1e-12 * std::max(1.0, eig.eigenvalues()(2))) {
    normals_[i] = kNoNormal;
    return;
  }
  normals_[i] = eig.eigenvectors().col(0).cast<float>().normalized();
}

const char* pointStateName(PointState state) {
  switch (state) {
    case PointState::kStatic:
      return "static";
    case PointState::kDynamic:
      return "dynamic";
    case PointState::kUnknown:
      break;
  }
  return "unknown";
}

PointState PointMap::state(std::size_t i) const {
  if (p_dynamic_[i] < params_.static_probability_threshold) return PointState::kStatic;
  if (p_dynamic_[i] >= params_.dynamic_probability_threshold) return PointState::kDynamic;
  return PointState::kUnknown;
}

namespace {
std::vector<std::size_t> indicesIn(const PointMap& map, PointState wanted) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.state(i) == wanted) out.push_back(i);
  }
  return out;
}
}  // namespace

std::vector<std::size_t> PointMap::staticIndices() const {
  return indicesIn(*this, PointState::kStatic);
}

std::vector<std::size_t> PointMap::dynamicIndices() const {
  return indicesIn(*this, PointState::kDynamic);
}

std::vector<std::size_t> PointMap::unknownIndices() const {
  return indicesIn(*this, PointState::kUnknown);
}

std::vector<std::size_t> PointMap::indicesWithin(const Eigen::Vector3f& center,
                                                 double radius_m) const {
  std::vector<int> found;
  tree_.radius(center, static_cast<float>(radius_m), &found);
  std::vector<std::size_t> out(found.begin(), found.end());
  const double r2 = radius_m * radius_m;
  for (std::size_t i = indexed_count_; i < positions_.size(); ++i) {
    if ((positions_[i] - center).squaredNorm() <= r2) out.push_back(i);
  }
  return out;
}

std::size_t PointMap::memoryBytes() const {
  return positions_.capacity() * sizeof(Eigen::Vector3f) +
         normals_.capacity() * sizeof(Eigen::Vector3f) + p_dynamic_.capacity() * sizeof(float) +
         observations_.capacity() * sizeof(std::uint32_t) +
         first_seen_s_.capacity() * sizeof(double) + last_seen_s_.capacity() * sizeof(double) +
         evidence_.capacity() * sizeof(PointEvidence) + tree_.memoryBytes();
}

}  // namespace asv_map_maintenance
