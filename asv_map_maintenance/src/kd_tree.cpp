#include "asv_map_maintenance/kd_tree.h"

#include <algorithm>
#include <numeric>

namespace asv_map_maintenance {

void KdTree::clear() {
  nodes_.clear();
  leaf_points_.clear();
  original_index_.clear();
}

void KdTree::build(const std::vector<Eigen::Vector3f>& points, int leaf_size) {
  clear();
  leaf_size_ = std::max(1, leaf_size);
  if (points.empty()) return;
  bounds_lo_ = bounds_hi_ = points.front();
  for (const Eigen::Vector3f& q : points) {
    bounds_lo_ = bounds_lo_.cwiseMin(q);
    bounds_hi_ = bounds_hi_.cwiseMax(q);
  }
  std::vector<std::int32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  nodes_.reserve(2 * points.size() / static_cast<std::size_t>(leaf_size_) + 2);
  buildRecursive(&order, 0, static_cast<std::int32_t>(order.size()), points);
  leaf_points_.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) leaf_points_[i] = points[order[i]];
  original_index_ = std::move(order);
}

std::int32_t KdTree::buildRecursive(std::vector<std::int32_t>* order, std::int32_t begin,
                                    std::int32_t end, const std::vector<Eigen::Vector3f>& points) {
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(Node{0.f, begin, end, -1, 0});
  if (end - begin <= leaf_size_) return id;
  Eigen::Vector3f lo = points[(*order)[begin]];
  Eigen::Vector3f hi = lo;
  for (std::int32_t i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points[(*order)[i]]);
    hi = hi.cwiseMax(points[(*order)[i]]);
  }
  int dim = 0;
  (hi - lo).maxCoeff(&dim);
  if (hi[dim] - lo[dim] <= 0.f) return id;  // all points identical: keep a (large) leaf
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order->begin() + begin, order->begin() + mid, order->begin() + end,
                   [&](std::int32_t a, std::int32_t b) { return points[a][dim] < points[b][dim]; });
  const float split = points[(*order)[mid]][dim];
  buildRecursive(order, begin, mid, points);
  const std::int32_t right = buildRecursive(order, mid, end, points);
  nodes_[id].split = split;
  nodes_[id].dim = dim;
  nodes_[id].right = right;
  return id;
}

int KdTree::nearest(const Eigen::Vector3f& query, float max_distance_sq, float* distance_sq) const {
  float best_d2 = max_distance_sq;
  std::int32_t best = -1;
  if (!nodes_.empty()) nearestRecursive(0, query, &best_d2, &best);
  if (distance_sq) *distance_sq = best_d2;
  return best < 0 ? -1 : original_index_[best];
}

int KdTree::nearestLeaf(const Eigen::Vector3f& query, float max_distance_sq, int hint_leaf,
                        float* distance_sq) const {
  float best_d2 = max_distance_sq;
  std::int32_t best = -1;
  if (hint_leaf >= 0 && hint_leaf < static_cast<int>(leaf_points_.size())) {
    const float d2 = (leaf_points_[hint_leaf] - query).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = hint_leaf;
    }
  }
  if (!nodes_.empty()) nearestRecursive(0, query, &best_d2, &best);
  if (distance_sq) *distance_sq = best_d2;
  return best;
}

void KdTree::nearestRecursive(std::int32_t node_id, const Eigen::Vector3f& q, float* best_d2,
                              std::int32_t* best) const {
  const Node& node = nodes_[node_id];
  if (node.right < 0) {
    for (std::int32_t i = node.begin; i < node.end; ++i) {
      const float d2 = (leaf_points_[i] - q).squaredNorm();
      if (d2 < *best_d2) {
        *best_d2 = d2;
        *best = i;
      }
    }
    return;
  }
  const float diff = q[node.dim] - node.split;
  const std::int32_t near_child = diff < 0.f ? node_id + 1 : node.right;
  const std::int32_t far_child = diff < 0.f ? node.right : node_id + 1;
  nearestRecursive(near_child, q, best_d2, best);
  if (diff * diff < *best_d2) nearestRecursive(far_child, q, best_d2, best);
}

void KdTree::knn(const Eigen::Vector3f& query, int k, float max_distance_sq,
                 std::vector<int>* indices, std::vector<float>* distances_sq) const {
  indices->clear();
  if (distances_sq) distances_sq->clear();
  if (nodes_.empty() || k <= 0) return;
  std::vector<std::pair<float, std::int32_t>> heap;
  heap.reserve(static_cast<std::size_t>(k) + 1);
  float worst_d2 = max_distance_sq;
  knnRecursive(0, query, k, &worst_d2, &heap);
  std::sort_heap(heap.begin(), heap.end());
  for (const auto& e : heap) {
    indices->push_back(original_index_[e.second]);
    if (distances_sq) distances_sq->push_back(e.first);
  }
}

void KdTree::knnRecursive(std::int32_t node_id, const Eigen::Vector3f& q, int k, float* worst_d2,
                          std::vector<std::pair<float, std::int32_t>>* heap) const {
  const Node& node = nodes_[node_id];
  if (node.right < 0) {
    for (std::int32_t i = node.begin; i < node.end; ++i) {
      const float d2 = (leaf_points_[i] - q).squaredNorm();
      if (d2 >= *worst_d2) continue;
      heap->emplace_back(d2, i);
      std::push_heap(heap->begin(), heap->end());
      if (static_cast<int>(heap->size()) > k) {
        std::pop_heap(heap->begin(), heap->end());
        heap->pop_back();
      }
      if (static_cast<int>(heap->size()) == k) *worst_d2 = heap->front().first;
    }
    return;
  }
  const float diff = q[node.dim] - node.split;
  const std::int32_t near_child = diff < 0.f ? node_id + 1 : node.right;
  const std::int32_t far_child = diff < 0.f ? node.right : node_id + 1;
  knnRecursive(near_child, q, k, worst_d2, heap);
  if (diff * diff < *worst_d2) knnRecursive(far_child, q, k, worst_d2, heap);
}

void KdTree::radius(const Eigen::Vector3f& query, float radius, std::vector<int>* indices) const {
  indices->clear();
  if (!nodes_.empty()) radiusRecursive(0, query, radius * radius, indices);
}

void KdTree::radiusRecursive(std::int32_t node_id, const Eigen::Vector3f& q, float r2,
                             std::vector<int>* out) const {
  const Node& node = nodes_[node_id];
  if (node.right < 0) {
    for (std::int32_t i = node.begin; i < node.end; ++i) {
      if ((leaf_points_[i] - q).squaredNorm() <= r2) out->push_back(original_index_[i]);
    }
    return;
  }
  const float diff = q[node.dim] - node.split;
  if (diff < 0.f || diff * diff <= r2) radiusRecursive(node_id + 1, q, r2, out);
  if (diff >= 0.f || diff * diff <= r2) radiusRecursive(node.right, q, r2, out);
}

std::size_t KdTree::memoryBytes() const {
  return nodes_.capacity() * sizeof(Node) + leaf_points_.capacity() * sizeof(Eigen::Vector3f) +
         original_index_.capacity() * sizeof(std::int32_t);
}

}  // namespace asv_map_maintenance
