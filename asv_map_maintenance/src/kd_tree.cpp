#include "asv_map_maintenance/kd_tree.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "parallel.h"

// The leaf scans run in the searches' innermost loop: a call per leaf would cost more than the
// scan of its dozen points.
#if defined(__GNUC__)
#define ASV_KD_INLINE inline __attribute__((always_inline))
#else
#define ASV_KD_INLINE inline
#endif

namespace asv_map_maintenance {

// C++14: std::min binds it by reference, which needs a definition outside the class.
constexpr std::int32_t KdTree::kScanBlock;

void KdTree::clear() {
  nodes_.clear();
  cells_.clear();
  parent_.clear();
  leaf_x_.clear();
  leaf_y_.clear();
  leaf_z_.clear();
  original_index_.clear();
}

void KdTree::build(const std::vector<Eigen::Vector3f>& points, int leaf_size, int threads) {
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
  const int workers = workerThreads(threads);
  const std::int32_t n = static_cast<std::int32_t>(order.size());
  if (workers <= 1) {
    buildRecursive(&nodes_, &order, 0, n, points, leaf_size_, 0, nullptr);
  } else {
    buildInParallel(&order, points, workers);
  }
  leaf_x_.resize(order.size());
  leaf_y_.resize(order.size());
  leaf_z_.resize(order.size());
  parallelFor(n, 1 << 16, workers, [&](std::int64_t begin, std::int64_t end, int) {
    for (std::int64_t i = begin; i < end; ++i) {
      const Eigen::Vector3f& p = points[order[i]];
      leaf_x_[i] = p.x();
      leaf_y_[i] = p.y();
      leaf_z_[i] = p.z();
    }
  });
  original_index_ = std::move(order);
  const float inf = std::numeric_limits<float>::infinity();
  cellsRecursive(0, Eigen::Vector3f::Constant(-inf), Eigen::Vector3f::Constant(inf));
}

void KdTree::cellsRecursive(std::int32_t id, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  if (cells_.size() != nodes_.size()) {
    cells_.resize(nodes_.size());
    parent_.assign(nodes_.size(), -1);
  }
  cells_[id] = Cell{lo, hi};
  const Node& node = nodes_[id];
  if (node.right < 0) return;
  Eigen::Vector3f left_hi = hi, right_lo = lo;
  left_hi[node.dim] = node.split;
  right_lo[node.dim] = node.split;
  parent_[id + 1] = parent_[node.right] = id;
  cellsRecursive(id + 1, lo, left_hi);
  cellsRecursive(node.right, right_lo, hi);
}

namespace {
// Marks a node that stands for a subtree built apart (index k: right = -2 - k).
constexpr std::int32_t kFirstSubtreeMark = -2;
}  // namespace

void KdTree::buildInParallel(std::vector<std::int32_t>* order,
                             const std::vector<Eigen::Vector3f>& points, int workers) {
  // The top levels serially (each split sorts its whole range: a few of the ~17 levels of a 1M
  // map), the 2^kTaskDepth subtrees below them in parallel into their own node vectors, then
  // spliced in the serial build's order (each left subtree right after its parent): the same
  // tree as the serial build for any thread count.
  constexpr int kTaskDepth = 4;
  std::vector<Node> top;
  std::vector<std::pair<std::int32_t, std::int32_t>> ranges;
  buildRecursive(&top, order, 0, static_cast<std::int32_t>(order->size()), points, leaf_size_,
                 kTaskDepth, &ranges);
  std::vector<std::vector<Node>> subtrees(ranges.size());
  parallelFor(static_cast<std::int64_t>(ranges.size()), 1, workers,
              [&](std::int64_t begin, std::int64_t end, int) {
                for (std::int64_t k = begin; k < end; ++k) {
                  buildRecursive(&subtrees[k], order, ranges[k].first, ranges[k].second, points,
                                 leaf_size_, 0, nullptr);
                }
              });
  spliceRecursive(top, 0, subtrees);
}

std::int32_t KdTree::spliceRecursive(const std::vector<Node>& top, std::int32_t top_id,
                                     const std::vector<std::vector<Node>>& subtrees) {
  const Node& node = top[top_id];
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  if (node.right <= kFirstSubtreeMark) {
    const std::vector<Node>& subtree = subtrees[kFirstSubtreeMark - node.right];
    for (Node copied : subtree) {
      if (copied.right >= 0) copied.right += id;
      nodes_.push_back(copied);
    }
    return id;
  }
  nodes_.push_back(node);
  if (node.right < 0) return id;  // a leaf of the top levels
  spliceRecursive(top, top_id + 1, subtrees);
  const std::int32_t right = spliceRecursive(top, node.right, subtrees);
  nodes_[id].right = right;
  return id;
}

std::int32_t KdTree::buildRecursive(std::vector<Node>* nodes, std::vector<std::int32_t>* order,
                                    std::int32_t begin, std::int32_t end,
                                    const std::vector<Eigen::Vector3f>& points, int leaf_size,
                                    int depth_left,
                                    std::vector<std::pair<std::int32_t, std::int32_t>>* ranges) {
  const std::int32_t id = static_cast<std::int32_t>(nodes->size());
  if (ranges && depth_left == 0) {
    nodes->push_back(
        Node{0.f, begin, end, kFirstSubtreeMark - static_cast<std::int32_t>(ranges->size()), 0});
    ranges->emplace_back(begin, end);
    return id;
  }
  nodes->push_back(Node{0.f, begin, end, -1, 0});
  if (end - begin <= leaf_size) return id;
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
  buildRecursive(nodes, order, begin, mid, points, leaf_size, depth_left - 1, ranges);
  const std::int32_t right =
      buildRecursive(nodes, order, mid, end, points, leaf_size, depth_left - 1, ranges);
  Node& node = (*nodes)[id];
  node.split = split;
  node.dim = dim;
  node.right = right;
  return id;
}

std::vector<KdTree::Subtree> KdTree::subtrees(std::int32_t max_points) const {
  std::vector<Subtree> out;
  if (!nodes_.empty()) subtreesRecursive(0, bounds_lo_, bounds_hi_, max_points, &out);
  return out;
}

void KdTree::subtreesRecursive(std::int32_t id, const Eigen::Vector3f& lo,
                               const Eigen::Vector3f& hi, std::int32_t max_points,
                               std::vector<Subtree>* out) const {
  const Node& node = nodes_[id];
  if (node.end - node.begin <= max_points || node.right < 0) {
    out->push_back(Subtree{id, lo, hi});
    return;
  }
  // The children's boxes as walk() computes them (left <= split <= right).
  Eigen::Vector3f left_hi = hi, right_lo = lo;
  left_hi[node.dim] = node.split;
  right_lo[node.dim] = node.split;
  subtreesRecursive(id + 1, lo, left_hi, max_points, out);
  subtreesRecursive(node.right, right_lo, hi, max_points, out);
}

int KdTree::nearest(const Eigen::Vector3f& query, float max_distance_sq, float* distance_sq) const {
  float best_d2 = max_distance_sq;
  std::int32_t best = -1, cell = -1;
  Eigen::Vector3f offsets = Eigen::Vector3f::Zero();
  if (!nodes_.empty()) nearestRecursive(0, query, &offsets, 0.f, &best_d2, &best, &cell);
  if (distance_sq) *distance_sq = best_d2;
  return best < 0 ? -1 : original_index_[best];
}

ASV_KD_INLINE void KdTree::squaredDistances(std::int32_t begin, std::int32_t n,
                                            const Eigen::Vector3f& q, float* d2) const {
  const float* x = leaf_x_.data() + begin;
  const float* y = leaf_y_.data() + begin;
  const float* z = leaf_z_.data() + begin;
  for (std::int32_t j = 0; j < n; ++j) {
    const float dx = x[j] - q.x(), dy = y[j] - q.y(), dz = z[j] - q.z();
    d2[j] = dx * dx + (dy * dy + dz * dz);
  }
}

ASV_KD_INLINE bool KdTree::scanLeaf(const Node& leaf, const Eigen::Vector3f& q, float* best_d2,
                                    std::int32_t* best) const {
  bool improved = false;
  float d2[kScanBlock];
  for (std::int32_t first = leaf.begin; first < leaf.end; first += kScanBlock) {
    const std::int32_t n = std::min(kScanBlock, leaf.end - first);
    squaredDistances(first, n, q, d2);
    for (std::int32_t j = 0; j < n; ++j) {
      const std::int32_t i = first + j;
      if (d2[j] < *best_d2 || (d2[j] == *best_d2 && i < *best)) {
        *best_d2 = d2[j];
        *best = i;
        improved = true;
      }
    }
  }
  return improved;
}

int KdTree::nearestLeaf(const Eigen::Vector3f& query, float max_distance_sq, NearestHint* hint,
                        float* distance_sq) const {
  float best_d2 = max_distance_sq;
  std::int32_t best = -1, best_cell = -1;
  const std::int32_t n_nodes = static_cast<std::int32_t>(nodes_.size());
  std::int32_t node = hint->cell;
  if (node >= 0 && node < n_nodes && nodes_[node].right < 0) {
    if (scanLeaf(nodes_[node], query, &best_d2, &best)) best_cell = node;
    for (;;) {
      // Every point outside the node lies on or beyond a face, so its distance (rounded as in
      // the scans: rounding is monotonic) is at least the face's: with each face farther than
      // the best, none can be nearer or tie with it.
      const Cell& cell = cells_[node];
      const Eigen::Vector3f to_lo = query - cell.lo, to_hi = cell.hi - query;
      const float face = std::min(to_lo.minCoeff(), to_hi.minCoeff());
      if ((face > 0.f && face * face > best_d2) || node == 0) break;
      const std::int32_t parent = parent_[node];
      const std::int32_t sibling = node == parent + 1 ? nodes_[parent].right : parent + 1;
      const Cell& box = cells_[sibling];
      Eigen::Vector3f offsets;
      for (int d = 0; d < 3; ++d)
        offsets[d] = query[d] < box.lo[d] ? query[d] - box.lo[d]
                                          : (query[d] > box.hi[d] ? query[d] - box.hi[d] : 0.f);
      const float box_d2 = offsets.squaredNorm();
      if (box_d2 <= best_d2)
        nearestRecursive(sibling, query, &offsets, box_d2, &best_d2, &best, &best_cell);
      node = parent;
    }
  } else if (!nodes_.empty()) {
    Eigen::Vector3f offsets = Eigen::Vector3f::Zero();
    nearestRecursive(0, query, &offsets, 0.f, &best_d2, &best, &best_cell);
  }
  hint->point = best;
  hint->cell = best < 0 ? -1 : best_cell;
  if (distance_sq) *distance_sq = best_d2;
  return best;
}

// The far child of a node lies beyond its split plane: its distance along the split axis is at
// least |diff|, which replaces that axis' share of the box distance (as nanoflann does). Visiting
// order is near child first; a child is skipped only when no point in it can be nearer or tie
// (ties go to the first point in leaf order, so the answer does not depend on the order).
void KdTree::nearestRecursive(std::int32_t node_id, const Eigen::Vector3f& q,
                              Eigen::Vector3f* offsets, float box_d2, float* best_d2,
                              std::int32_t* best, std::int32_t* best_cell) const {
  const Node& node = nodes_[node_id];
  if (node.right < 0) {
    if (scanLeaf(node, q, best_d2, best)) *best_cell = node_id;
    return;
  }
  const float diff = q[node.dim] - node.split;
  const std::int32_t near_child = diff < 0.f ? node_id + 1 : node.right;
  const std::int32_t far_child = diff < 0.f ? node.right : node_id + 1;
  nearestRecursive(near_child, q, offsets, box_d2, best_d2, best, best_cell);
  const float old_offset = (*offsets)[node.dim];
  const float far_d2 = box_d2 - old_offset * old_offset + diff * diff;
  if (far_d2 <= *best_d2) {
    (*offsets)[node.dim] = diff;
    nearestRecursive(far_child, q, offsets, far_d2, best_d2, best, best_cell);
    (*offsets)[node.dim] = old_offset;
  }
}

// The k best candidates by (squared distance, leaf index), kept sorted: a fixed-capacity insertion
// list (k is a neighbourhood size, tens) in a per-thread buffer, so a query allocates nothing.
struct KdTree::KnnResult {
  KnnResult(int k, float max_d2) : k(static_cast<std::size_t>(k)), max_d2(max_d2) {
    static thread_local std::vector<std::pair<float, std::int32_t>> buffer;
    buffer.resize(this->k);
    items = buffer.data();
  }
  // Candidates must be below this [m^2] (ties at the k-th distance may still enter).
  float bound() const { return count < k ? max_d2 : items[count - 1].first; }
  void offer(float d2, std::int32_t leaf) {
    if (count == k) {
      const auto& worst = items[count - 1];
      if (d2 > worst.first || (d2 == worst.first && leaf > worst.second)) return;
    } else if (!(d2 < max_d2)) {
      return;
    }
    std::size_t pos = count < k ? count++ : count - 1;
    const std::pair<float, std::int32_t> item(d2, leaf);
    while (pos > 0 && item < items[pos - 1]) {
      items[pos] = items[pos - 1];
      --pos;
    }
    items[pos] = item;
  }
  const std::size_t k;
  const float max_d2;
  std::size_t count = 0;
  std::pair<float, std::int32_t>* items = nullptr;
};

void KdTree::knn(const Eigen::Vector3f& query, int k, float max_distance_sq,
                 std::vector<int>* indices, std::vector<float>* distances_sq) const {
  indices->clear();
  if (distances_sq) distances_sq->clear();
  if (nodes_.empty() || k <= 0) return;
  KnnResult result(k, max_distance_sq);
  Eigen::Vector3f offsets = Eigen::Vector3f::Zero();
  knnRecursive(0, query, &offsets, 0.f, &result);
  for (std::size_t i = 0; i < result.count; ++i) {
    indices->push_back(original_index_[result.items[i].second]);
    if (distances_sq) distances_sq->push_back(result.items[i].first);
  }
}

void KdTree::knnRecursive(std::int32_t node_id, const Eigen::Vector3f& q, Eigen::Vector3f* offsets,
                          float box_d2, KnnResult* result) const {
  const Node& node = nodes_[node_id];
  if (node.right < 0) {
    float d2[kScanBlock];
    for (std::int32_t first = node.begin; first < node.end; first += kScanBlock) {
      const std::int32_t n = std::min(kScanBlock, node.end - first);
      squaredDistances(first, n, q, d2);
      for (std::int32_t j = 0; j < n; ++j)
        if (d2[j] <= result->bound()) result->offer(d2[j], first + j);
    }
    return;
  }
  const float diff = q[node.dim] - node.split;
  const std::int32_t near_child = diff < 0.f ? node_id + 1 : node.right;
  const std::int32_t far_child = diff < 0.f ? node.right : node_id + 1;
  knnRecursive(near_child, q, offsets, box_d2, result);
  const float old_offset = (*offsets)[node.dim];
  const float far_d2 = box_d2 - old_offset * old_offset + diff * diff;
  // <=: a point at exactly the k-th distance with a lower leaf index still replaces it.
  if (far_d2 <= result->bound()) {
    (*offsets)[node.dim] = diff;
    knnRecursive(far_child, q, offsets, far_d2, result);
    (*offsets)[node.dim] = old_offset;
  }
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
      if ((leafPoint(i) - q).squaredNorm() <= r2) out->push_back(original_index_[i]);
    }
    return;
  }
  const float diff = q[node.dim] - node.split;
  if (diff < 0.f || diff * diff <= r2) radiusRecursive(node_id + 1, q, r2, out);
  if (diff >= 0.f || diff * diff <= r2) radiusRecursive(node.right, q, r2, out);
}

std::size_t KdTree::memoryBytes() const {
  return nodes_.capacity() * sizeof(Node) + cells_.capacity() * sizeof(Cell) +
         parent_.capacity() * sizeof(std::int32_t) +
         (leaf_x_.capacity() + leaf_y_.capacity() + leaf_z_.capacity()) * sizeof(float) +
         original_index_.capacity() * sizeof(std::int32_t);
}

}  // namespace asv_map_maintenance
